// Double walls: a face whose residuals fall into two clusters split into its two surfaces.
#include "segmenter.h"

namespace c2c::segment_detail {

Clusters two_means(const std::vector<double>& d) {
  Clusters c;
  if (d.empty()) return c;
  c.lo = *std::min_element(d.begin(), d.end());
  c.hi = *std::max_element(d.begin(), d.end());
  for (int it = 0; it < 30; ++it) {
    const double t = 0.5 * (c.lo + c.hi);
    double sum[2] = {0, 0}, n[2] = {0, 0};
    for (double x : d) sum[x >= t] += x, n[x >= t] += 1;
    if (!n[0] || !n[1]) break;
    c.lo = sum[0] / n[0];
    c.hi = sum[1] / n[1];
  }
  c.threshold = 0.5 * (c.lo + c.hi);
  const double w = 0.125 * (c.hi - c.lo);
  std::size_t valley = 0, lo = 0, hi = 0;
  for (double x : d) {
    valley += std::abs(x - c.threshold) <= w;
    lo += std::abs(x - c.lo) <= w;
    hi += std::abs(x - c.hi) <= w;
  }
  c.valley = valley * 4 < 3 * std::min(lo, hi);
  return c;
}

void Segmenter::split_double_walls() {
  const std::vector<std::vector<PointId>> members = face_members();
  for (std::size_t f = 0, count = faces_.size(); f < count; ++f) {
    const std::vector<PointId>& ids = members[f];
    if (!faces_[f].surface || ids.size() < 2 * min_face_) continue;
    const Surface& whole = *faces_[f].surface;
    const auto residuals = [&](const Surface& s) {
      std::vector<double> d(ids.size());
      for (std::size_t k = 0; k < ids.size(); ++k) d[k] = signed_distance(s, pts_[ids[k]]);
      return d;
    };
    const std::vector<double> d = residuals(whole);
    const double threshold = two_means(d).threshold;
    std::vector<char> in_b(ids.size());
    for (std::size_t k = 0; k < ids.size(); ++k) in_b[k] = d[k] >= threshold;
    std::optional<Surface> a = whole, b = whole;
    for (int round = 0; round < 3 && a && b; ++round) {
      std::vector<PointId> part[2];
      for (std::size_t k = 0; k < ids.size(); ++k) part[in_b[k] ? 1 : 0].push_back(ids[k]);
      if (part[0].size() < min_face_ || part[1].size() < min_face_)
        a.reset();
      else
        a = refine(*a, part[0]), b = refine(*b, part[1]);
      if (!a || !b) break;
      for (std::size_t k = 0; k < ids.size(); ++k)
        in_b[k] = std::abs(signed_distance(*b, pts_[ids[k]])) <
                  std::abs(signed_distance(*a, pts_[ids[k]]));
    }
    if (!a || !b) continue;
    const std::size_t nb = std::count(in_b.begin(), in_b.end(), 1);
    if (nb < min_face_ || ids.size() - nb < min_face_) continue;
    const Clusters c = two_means(residuals(*a));
    if (!(c.hi - c.lo > 0.5 * eps_) || !c.valley) continue;
    // Two walls face away from each other, the material between them (a tube's outer and inner
    // walls); two layers that face the same way are one surface seen twice, each view shifted
    // by its own warp (a pipe's top seen 0.55 mm apart from two views of a depth camera under
    // 0.37-mm noise), and stay one face. Which way a point faces is read on `whole`'s normal
    // field, the same for both layers.
    double facing[2] = {0, 0};
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const double along = surface_normal(whole, pts_[ids[k]]).dot(normals_[ids[k]]);
      facing[in_b[k] ? 1 : 0] += along > 0 ? 1 : -1;
    }
    facing[0] /= double(ids.size() - nb);
    facing[1] /= double(nb);
    constexpr double kFacing = 0.5;  // three quarters of a layer's normals on one side
    if ((facing[0] > kFacing && facing[1] > kFacing) ||
        (facing[0] < -kFacing && facing[1] < -kFacing))
      continue;
    const int other = static_cast<int>(faces_.size());
    faces_.push_back(SegmentFace{b, {}, 0.0, 0.0, faces_[f].kind_rule});
    faces_[f].surface = a;
    for (std::size_t k = 0; k < ids.size(); ++k) label_[ids[k]] = in_b[k] ? other : int(f);
  }
}

}  // namespace c2c::segment_detail
