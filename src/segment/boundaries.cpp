// Boundaries: border points given to the face that explains them best, free points joined, what
// no surface explains kept as unknown regions.
#include "segmenter.h"

namespace c2c::segment_detail {

void Segmenter::reassign_boundaries() {
  std::vector<char> queued(pts_.size(), 0);
  std::vector<PointId> work;
  for (std::size_t i = 0; i < pts_.size(); ++i)
    for (PointId q : graph_.of(i))
      if (label_[q] != label_[i] && surface_of(label_[i])) {
        work.push_back(static_cast<PointId>(i));
        queued[i] = 1;
        break;
      }
  std::size_t budget = 30 * pts_.size();  // moves, a guard against oscillation
  while (!work.empty() && budget > 0) {
    std::vector<PointId> next;
    for (PointId i : work) {
      queued[i] = 0;
      const int own = label_[i];
      const Surface* own_surface = surface_of(own);
      if (!own_surface) continue;
      double best = std::abs(signed_distance(*own_surface, pts_[i]));
      int to = own;
      for (PointId q : graph_.of(i)) {
        const int l = label_[q];
        const Surface* s = surface_of(l);
        if (!s || l == to || l == own || colour_edge(i, q)) continue;
        const double d = std::abs(signed_distance(*s, pts_[i]));
        if (d < best && accepts(*s, i)) {
          best = d;
          to = l;
        }
      }
      if (to == own) continue;
      label_[i] = to;
      --budget;
      for (PointId q : graph_.of(i))
        if (!queued[q] && surface_of(label_[q]) && label_[q] != to) {
          queued[q] = 1;
          next.push_back(q);
        }
    }
    work = std::move(next);
  }
  join_free_points();
}

void Segmenter::join_free_points(int rings) {
  for (int pass = 0; pass < rings; ++pass) {
    std::vector<std::pair<PointId, int>> joins;
    for (std::size_t i = 0; i < pts_.size(); ++i) {
      if (label_[i] >= 0) continue;
      double best = eps_;
      int to = -1;
      for (PointId q : graph_.of(i)) {
        const int l = label_[q];
        const Surface* s = surface_of(l);
        if (!s || l == to) continue;
        const double d = std::abs(signed_distance(*s, pts_[i]));
        if (d <= best) {
          best = d;
          to = l;
        }
      }
      if (to >= 0) joins.emplace_back(static_cast<PointId>(i), to);
    }
    if (joins.empty()) break;
    for (const auto& [i, l] : joins) label_[i] = l;
  }
}

void Segmenter::mark_unknown_regions() {
  // Unknown regions already there (carried from a coarse segmentation) take the free points
  // they touch first.
  std::vector<PointId> front;
  for (std::size_t i = 0; i < pts_.size(); ++i)
    if (label_[i] >= 0 && !faces_[label_[i]].surface) front.push_back(static_cast<PointId>(i));
  for (std::size_t h = 0; h < front.size(); ++h)
    for (PointId q : graph_.of(front[h]))
      if (label_[q] == -1) {
        label_[q] = label_[front[h]];
        front.push_back(q);
      }
  std::vector<PointId> region;
  for (std::size_t s = 0; s < pts_.size(); ++s) {
    if (label_[s] != -1) continue;
    const int id = static_cast<int>(faces_.size());
    region.assign(1, static_cast<PointId>(s));
    label_[s] = id;
    for (std::size_t h = 0; h < region.size(); ++h)
      for (PointId q : graph_.of(region[h]))
        if (label_[q] == -1) {
          label_[q] = id;
          region.push_back(q);
        }
    if (region.size() >= 2 * min_face_) {
      faces_.push_back(SegmentFace{std::nullopt, region, 0.0, 0.0, {}});
    } else {
      for (PointId i : region) label_[i] = -2;  // visited, stays unassigned
    }
  }
  for (int& l : label_)
    if (l == -2) l = -1;
}

}  // namespace c2c::segment_detail
