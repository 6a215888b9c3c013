// Growth: regions grown from seed patches, smoothest first, re-selecting their kind as they grow;
// misfits freed and grown again.
#include "segmenter.h"

namespace c2c::segment_detail {

void Segmenter::grow_faces(std::vector<char>& tried, const ProgressFn& progress) {
  std::size_t assigned = 0, visited = 0;
  for (int l : label_) assigned += l >= 0;
  for (PointId seed : order_) {
    ++visited;
    if (label_[seed] >= 0 || tried[seed]) continue;
    if (deadline_.passed()) break;
    tried[seed] = 1;
    auto face = grow_from(seed, tried);
    if (!face) continue;
    assigned += face->points.size();
    faces_.push_back(std::move(*face));
    report_progress(progress, "segmenting",
                    std::max(double(assigned), double(visited)) / double(pts_.size()));
  }
}

bool Segmenter::free_misfits(std::vector<char>& tried) {
  const std::vector<std::vector<PointId>> members = face_members();
  std::vector<std::pair<double, std::size_t>> misses;  // (rms, face)
  std::size_t total = 0;
  for (std::size_t f = 0; f < faces_.size(); ++f)
    if (faces_[f].surface && members[f].size() >= min_face_) {
      misses.emplace_back(rms(*faces_[f].surface, members[f]), f);
      total += members[f].size();
    }
  if (misses.size() < 2) return false;
  std::vector<std::pair<double, std::size_t>> sorted = misses;
  std::sort(sorted.begin(), sorted.end());
  double median = sorted.back().first;
  for (std::size_t k = 0, seen = 0; k < sorted.size(); ++k)
    if ((seen += members[sorted[k].second].size()) * 2 >= total) {
      median = sorted[k].first;
      break;
    }
  const double reference = std::max(median, noise_);  // not the rounding of noise-free faces
  bool freed = false;
  for (const auto& [r, f] : misses) {
    if (r <= kClearlyWorse * reference) continue;
    for (PointId i : members[f]) label_[i] = -1, tried[i] = 0;
    faces_[f].points.clear();
    freed = true;
  }
  if (freed) join_free_points(std::numeric_limits<int>::max());
  return freed;
}

std::optional<Surface> Segmenter::seed_surface(PointId seed, std::size_t size,
                                               std::vector<PointId>& patch,
                                               std::vector<PointId>& region) {
  constexpr int kInPatch = -3;
  patch.assign(1, seed);
  region.clear();
  label_[seed] = kInPatch;
  for (std::size_t h = 0; h < patch.size() && patch.size() < size; ++h)
    for (PointId q : graph_.of(patch[h]))
      if (label_[q] == -1 && patch.size() < size && !colour_edge(patch[h], q)) {
        label_[q] = kInPatch;
        patch.push_back(q);
      }
  for (PointId i : patch) label_[i] = -1;
  if (patch.size() < size / 2) return std::nullopt;
  const auto sel = selection(patch, /*seed=*/true);
  if (!sel) return std::nullopt;
  std::vector<std::size_t> by_score;
  for (std::size_t c = 0; c < sel->candidates.size(); ++c) by_score.push_back(c);
  std::stable_sort(by_score.begin(), by_score.end(),
                   [&](std::size_t a, std::size_t b) { return sel->scores[a] < sel->scores[b]; });
  std::vector<Surface> tries{sel->best.surface};
  for (std::size_t c : by_score) tries.push_back(sel->candidates[c].surface);
  for (const Surface& t : tries) {
    region.clear();
    for (PointId i : patch)
      if (accepts(t, i)) region.push_back(i);
    if (region.size() >= patch.size() * 3 / 4) return t;
  }
  return std::nullopt;
}

std::optional<SegmentFace> Segmenter::grow_from(PointId seed, std::vector<char>& tried) {
  const int id = static_cast<int>(faces_.size());
  // A patch that straddles an edge fails; a quarter of it (half the radius) may lie on one
  // face: a 5-mm ring at the end of a tube under 0.7-mm noise holds no full-size patch.
  std::vector<PointId> patch, region;
  std::optional<Surface> surface;
  for (const std::size_t size : {std::size_t(seed_size_), std::size_t(seed_size_) / 4}) {
    if (size < 30) break;
    if ((surface = seed_surface(seed, size, patch, region))) break;
  }
  if (!surface) {  // its neighbours would fail the same way
    for (PointId i : patch) tried[i] = 1;
    return std::nullopt;
  }
  for (PointId i : region) label_[i] = id;
  std::vector<PointId> frontier = region;
  std::size_t next_refit = region.size() * 2, next_select = region.size() * 8;
  while (!frontier.empty()) {
    // The free neighbours of the frontier, each once, in the order they are first reached
    // (across no colour edge); those the surface accepts join.
    constexpr int kCandidate = -3;
    std::vector<PointId> candidates, grown;
    for (PointId p : frontier)
      for (PointId q : graph_.of(p))
        if (label_[q] == -1 && !colour_edge(p, q)) {
          label_[q] = kCandidate;
          candidates.push_back(q);
        }
    const std::vector<char> ok = accepted(*surface, candidates);
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      label_[candidates[k]] = ok[k] ? id : -1;
      if (ok[k]) {
        region.push_back(candidates[k]);
        grown.push_back(candidates[k]);
      }
    }
    frontier = std::move(grown);
    if (region.size() >= next_refit) {
      std::optional<Surface> s2 = region.size() >= next_select
                                      ? select(core(region, core_rings_ - 1), &region)
                                      : refine(*surface, region);
      if (region.size() >= next_select) next_select *= 4;
      next_refit = region.size() * 3 / 2;
      if (s2) {
        surface = s2;
        prune(region, *surface, id);
        // Points refused under the old surface may be welcome now: grow again from the border.
        frontier = bordering(region, [&](PointId q) { return label_[q] < 0; });
      }
    }
  }
  if (region.size() >= min_face_) {
    // The kind is decided on the core; the surface is then refined on the whole region.
    if (auto s2 = select(core(region, core_rings_), &region)) {
      if (auto s3 = refine(*s2, region)) s2 = s3;
      surface = s2;
      prune(region, *surface, id);
    }
  }
  if (region.size() < min_face_) {
    for (PointId i : region) {
      label_[i] = -1;
      tried[i] = 1;
    }
    return std::nullopt;
  }
  SegmentFace face;
  face.surface = surface;
  face.points = std::move(region);
  return face;
}

}  // namespace c2c::segment_detail
