// Free-form faces: B-splines for unions of smooth analytic fragments (see merge_free_form).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "c2c/core/union_find.h"
#include "c2c/fit/bspline.h"
#include "segmenter.h"

namespace c2c::segment_detail {

void Segmenter::merge_free_form() {
  sync_points();
  const double smooth = std::cos(10 * std::numbers::pi / 180);
  // A fragment of a free-form surface is a piece of a larger analytic surface: its fitted
  // normals stay within 60 degrees of their mean (a fragment on a steep ridge of a sheet sweeps
  // 54). A bore, a boss or a full cone sweeps them further and never joins; a fillet (45 either
  // way) and a sphere's corner (54.7) are gentle by this test, and what keeps a plane with its
  // fillets out is the next rule and the score. A group needs two curved fragments: planes alone
  // are planes (fragments of a warped one are the scanner's systematic error), and a plane with
  // one curved face is a plane and its blend.
  const double gentle_cos = std::cos(60 * std::numbers::pi / 180);
  std::vector<char> gentle(faces_.size(), 0);
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    const SegmentFace& face = faces_[f];
    if (!face.surface || face.points.empty()) continue;
    std::vector<Vec3> n;
    const std::size_t stride = std::max<std::size_t>(1, face.points.size() / 256);
    for (std::size_t k = 0; k < face.points.size(); k += stride)
      n.push_back(surface_normal(*face.surface, pts_[face.points[k]]));
    Vec3 mean = Vec3::Zero();
    for (const Vec3& v : n) mean += v;
    if (!(mean.norm() > 0)) continue;
    mean.normalize();
    gentle[f] =
        std::all_of(n.begin(), n.end(), [&](const Vec3& v) { return v.dot(mean) >= gentle_cos; });
  }
  UnionFind groups(faces_.size());
  std::vector<std::pair<std::pair<int, int>, int>> smooth_edges;  // face pair, graph edges
  for (const auto& [ab, c] : boundary_smoothness())
    if (c.first >= 5 && c.second / c.first >= smooth && gentle[ab.first] && gentle[ab.second]) {
      groups.join(ab.first, ab.second);
      smooth_edges.push_back({ab, c.first});
    }
  std::vector<std::vector<int>> members(faces_.size());
  for (std::size_t f = 0; f < faces_.size(); ++f)
    if (faces_[f].surface && !faces_[f].points.empty())
      members[groups.find(static_cast<int>(f))].push_back(static_cast<int>(f));
  const double sigma2 = noise_ * noise_;
  BSplineFitOptions options;
  options.noise = noise_;
  for (const std::vector<int>& group : members) {
    const auto curved = std::count_if(group.begin(), group.end(), [&](int f) {
      return kind_of(*faces_[f].surface) != SurfaceKind::kPlane;
    });
    if (curved < 2) continue;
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
    // The fragments' boundaries are part of their description: a bit for each graph edge across
    // them, at the subsample's density (a boundary's points thin as the square root).
    const int root = groups.find(group.front());
    double crossing = 0;
    for (const auto& [ab, edges] : smooth_edges)
      if (groups.find(ab.first) == root) crossing += edges;
    fragments_cost +=
        std::log(2.0) * crossing *
        std::sqrt(static_cast<double>(sample.size()) / static_cast<double>(all.size()));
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
