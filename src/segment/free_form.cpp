// Free-form faces: B-splines for unions of smooth analytic fragments (see merge_free_form).
#include <cmath>
#include <numbers>

#include "c2c/core/union_find.h"
#include "c2c/fit/bspline.h"
#include "segmenter.h"

namespace c2c::segment_detail {

void Segmenter::merge_free_form() {
  sync_points();
  const double smooth = std::cos(10 * std::numbers::pi / 180);
  UnionFind groups(faces_.size());
  for (const auto& [ab, c] : boundary_smoothness())
    if (c.first >= 5 && c.second / c.first >= smooth) groups.join(ab.first, ab.second);
  std::vector<std::vector<int>> members(faces_.size());
  for (std::size_t f = 0; f < faces_.size(); ++f)
    if (faces_[f].surface && !faces_[f].points.empty())
      members[groups.find(static_cast<int>(f))].push_back(static_cast<int>(f));
  const double sigma2 = noise_ * noise_;
  BSplineFitOptions options;
  options.noise = noise_;
  for (const std::vector<int>& group : members) {
    if (group.size() < 3) continue;
    std::vector<PointId> all;
    for (int f : group) all.insert(all.end(), faces_[f].points.begin(), faces_[f].points.end());
    std::sort(all.begin(), all.end());
    const std::vector<Vec3> sample = subset(all, false);
    const auto fit = fit_bspline(sample, options);
    if (!fit || fit->rms > kFreeFormSigmas * noise_) continue;
    const double ln_n = std::log(static_cast<double>(sample.size()));
    const auto& b = std::get<BSpline>(fit->surface);
    const double spline_cost = fit->rms * fit->rms * static_cast<double>(sample.size()) / sigma2 +
                               static_cast<double>(b.heights.size()) * ln_n;
    double fragments_cost = 0;
    for (int f : group) fragments_cost += parameter_count(kind_of(*faces_[f].surface)) * ln_n;
    const std::size_t n = all.size(), m = sample.size();
    for (std::size_t k = 0; k < m; ++k) {
      const PointId i = all[k * n / m];
      const double d = signed_distance(*faces_[label_[i]].surface, pts_[i]);
      fragments_cost += d * d / sigma2;
    }
    if (!(spline_cost < fragments_cost)) continue;
    const int host = group.front();
    for (int f : group) faces_[f].points.clear();
    for (PointId i : all) label_[i] = host;
    faces_[host].points = std::move(all);
    faces_[host].surface = fit->surface;
    faces_[host].kind_rule =
        "a B-spline: it explains the smooth fragments' union within the noise at a lower score";
  }
}

}  // namespace c2c::segment_detail
