#include "c2c/segment/segmentation.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <unordered_map>

#include "c2c/fit/geometric_fit.h"
#include "c2c/fit/select_surface.h"
#include "c2c/neigh/normals.h"

namespace c2c {

namespace {

using Vec3 = Eigen::Vector3d;
constexpr std::size_t kFitPoints = 2048;  // refits use at most this many (strided) points

// What the segmenter derives from the scan: its tolerances and sizes.
struct Tolerances {
  double eps = 0;      // distance tolerance
  double cos_max = 0;  // cosine of the normal-angle tolerance
  double noise = 0;    // sigma the kind choice scores against
  std::size_t min_face = 30;
  int seed_size = 30;
  int core_rings = 3;  // border rings left out when a region's kind is decided
};

// The tolerances for `n` points `spacing` apart, whose normals were estimated over
// `normal_neighbours` points.
Tolerances derive_tolerances(std::size_t n, double spacing, double normal_neighbours, const ScanStats& stats,
                             const SegmentOptions& options) {
  Tolerances t;
  spacing = std::max(spacing, 1e-300);
  t.eps = options.tolerance.value_or(std::max(3.0 * stats.noise, 0.2 * spacing));
  // PCA normals over k neighbours in a disc of radius R ~ spacing sqrt(k / pi) tilt by about
  // 2 sigma / (R sqrt(k)) under noise sigma: the angle tolerance is at least three times that,
  // with k the neighbours the normals were estimated over (64 at 1% noise: 25 degrees, where
  // the graph's 12 would allow 75 and a 4-mm chamfer under 0.7-mm noise would join the faces
  // beside it).
  const double k = options.normal_neighbours ? double(*options.normal_neighbours) : normal_neighbours;
  const double radius = spacing * std::sqrt(k / std::numbers::pi);
  const double normal_noise = std::atan(2 * stats.noise / (radius * std::sqrt(k)));
  const double angle = std::clamp(std::max(options.max_angle_deg * std::numbers::pi / 180, 3 * normal_noise),
                                  0.0, 75 * std::numbers::pi / 180);
  t.cos_max = std::cos(angle);
  t.min_face = options.min_face_points.value_or(std::max<std::size_t>(30, n / 2000));
  t.noise = std::max(stats.noise, 0.05 * spacing);
  const double r = 5 * stats.noise / spacing;
  t.core_rings = static_cast<int>(std::clamp(std::ceil(1.5 * t.eps / spacing), 3.0, 20.0));
  t.seed_size = options.seed_size.value_or(static_cast<int>(std::clamp(std::numbers::pi * r * r, 30.0, 2000.0)));
  return t;
}

// Two clusters of values by 1-D 2-means: their means, the threshold between them, and whether a
// valley divides them: values within an eighth of the gap of the threshold under 3/4 as dense as
// about the sparser mean (a normal law split so is 1.4 times as dense at the threshold, a
// uniform one as dense; two walls four sigmas apart, one holding 60% of the points, 0.4 times).
struct Clusters {
  double lo = 0, hi = 0, threshold = 0;
  bool valley = false;
};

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

class Segmenter {
 public:
  Segmenter(const PointCloud& cloud, const Neighborhoods& graph, const std::vector<Vec3>& normals,
            const Tolerances& tolerances, const SegmentOptions& options)
      : pts_(cloud.positions), graph_(graph), normals_(normals), options_(options),
        label_(cloud.size(), -1), scratch_(cloud.size(), 0), eps_(tolerances.eps),
        cos_max_(tolerances.cos_max), noise_(tolerances.noise), min_face_(tolerances.min_face),
        seed_size_(tolerances.seed_size), core_rings_(tolerances.core_rings) {
    if (options.use_color && cloud.has_colors()) {
      colors_ = &cloud.colors;
      // Each point's colour averaged over its neighbourhood: texture and sensor speckle average
      // out, an edge between two colours stays.
      colour_.resize(cloud.size());
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        Eigen::Vector3f sum = raw_colour(static_cast<PointId>(i));
        for (PointId q : graph.of(i)) sum += raw_colour(q);
        colour_[i] = sum / float(graph.of(i).size() + 1);
      }
    }
  }

  Segmentation run(const ProgressFn& progress) {
    start_ = std::chrono::steady_clock::now();
    std::vector<float> variation;
    estimate_normals(pts_, graph_, &variation);
    order_.resize(pts_.size());
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<PointId>(i);
    std::stable_sort(order_.begin(), order_.end(),
                     [&](PointId a, PointId b) { return variation[a] < variation[b]; });
    std::vector<char> tried(pts_.size(), 0);
    for (int pass = 0; pass < 2; ++pass) {
      grow_faces(tried, progress);
      merge_faces();
      merge_fragments();
      reassign_boundaries();
      settle_tangent_contacts();
      dissolve_explained_faces();
      settle_kinds();
      merge_faces();
      if (pass == 1 || !free_misfits(tried)) break;
    }
    split_double_walls();
    mark_unknown_regions();
    report_progress(progress, "segmenting", 1.0);
    return finish();
  }

  // The labels of a segmentation of a subsample (`cell`: each point's subsample point) carried
  // to every point: a point takes its cell's face where that face's surface accepts it (an
  // unknown region takes all of its cells' points); then the boundaries are settled at full
  // resolution, and what no face reaches is unknown or unassigned as before.
  Segmentation refine_from(const Segmentation& coarse, const std::vector<PointId>& cell) {
    for (const SegmentFace& f : coarse.faces) faces_.push_back(SegmentFace{f.surface, {}, 0.0, 0.0});
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pts_.size(), 4096), [&](const auto& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        const int l = coarse.labels[cell[i]];
        const bool keep = l >= 0 && (!faces_[l].surface || accepts(*faces_[l].surface, static_cast<PointId>(i)));
        label_[i] = keep ? l : -1;
      }
    });
    reassign_boundaries();
    mark_unknown_regions();
    return finish();
  }

 private:
  // Regions grown from the free points that have not yet failed as seeds, smoothest first.
  void grow_faces(std::vector<char>& tried, const ProgressFn& progress) {
    std::size_t assigned = 0, visited = 0;
    for (int l : label_) assigned += l >= 0;
    for (PointId seed : order_) {
      ++visited;
      if (label_[seed] >= 0 || tried[seed]) continue;
      if (options_.time_limit_s > 0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() > options_.time_limit_s)
        break;
      tried[seed] = 1;
      auto face = grow_from(seed, tried);
      if (!face) continue;
      assigned += face->points.size();
      faces_.push_back(std::move(*face));
      report_progress(progress, "segmenting", std::max(double(assigned), double(visited)) / double(pts_.size()));
    }
  }

  // A face whose surface misses its points clearly more than the scan's faces do (by 1.1 times
  // the point-weighted median rms of the faces, or of the noise when that is larger) is a region grown across an edge its tolerances
  // could not see (a plane that bent round the 16-degree crease where a cylinder rises out of it,
  // into a 140-mm cylinder). Its points are freed: the neighbours take what their surfaces
  // explain (as far as they reach: the plane that the crease cut off is taken back whole), the
  // rest grows again (returns whether any face was freed).
  bool free_misfits(std::vector<char>& tried) {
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
      if (r <= 1.1 * reference) continue;
      for (PointId i : members[f]) label_[i] = -1, tried[i] = 0;
      faces_[f].points.clear();
      freed = true;
    }
    if (freed) join_free_points(std::numeric_limits<int>::max());
    return freed;
  }

  // Growth takes a point on distance and normal; the stages after it judge a face's surface on
  // distances (and rms) alone, since within a normal neighbourhood's radius of an edge the
  // normals are blurred, and on a 6-mm face that is half of it.
  bool within(const Surface& s, PointId i) const { return std::abs(signed_distance(s, pts_[i])) <= eps_; }
  bool accepts(const Surface& s, PointId i) const {
    return within(s, i) && std::abs(surface_normal(s, pts_[i]).dot(normals_[i])) >= cos_max_;
  }
  // The points of `ids`, in order, that have a neighbour q with outside(q): found in parallel.
  template <typename Outside>
  std::vector<PointId> bordering(const std::vector<PointId>& ids, const Outside& outside) const {
    std::vector<char> on(ids.size(), 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ids.size(), 4096), [&](const auto& r) {
      for (std::size_t k = r.begin(); k != r.end(); ++k)
        for (PointId q : graph_.of(ids[k]))
          if (outside(q)) {
            on[k] = 1;
            break;
          }
    });
    std::vector<PointId> out;
    for (std::size_t k = 0; k < ids.size(); ++k)
      if (on[k]) out.push_back(ids[k]);
    return out;
  }
  // accepts() of each point, evaluated in parallel.
  std::vector<char> accepted(const Surface& s, const std::vector<PointId>& ids) const {
    std::vector<char> ok(ids.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ids.size(), 1024), [&](const auto& r) {
      for (std::size_t k = r.begin(); k != r.end(); ++k) ok[k] = accepts(s, ids[k]);
    });
    return ok;
  }

  // Each face's points, as the labels now say.
  std::vector<std::vector<PointId>> face_members() const {
    std::vector<std::vector<PointId>> members(faces_.size());
    for (std::size_t i = 0; i < pts_.size(); ++i)
      if (label_[i] >= 0) members[label_[i]].push_back(static_cast<PointId>(i));
    return members;
  }
  double sum_squares(const Surface& s, const std::vector<PointId>& ids) const {
    double sum = 0;
    for (PointId i : ids) {
      const double d = signed_distance(s, pts_[i]);
      sum += d * d;
    }
    return sum;
  }
  double rms(const Surface& s, const std::vector<PointId>& ids) const {
    return ids.empty() ? 0.0 : std::sqrt(sum_squares(s, ids) / double(ids.size()));
  }

  // Each face's point list made what the labels say (the stages after growth move labels only).
  void sync_points() {
    std::vector<std::vector<PointId>> members = face_members();
    for (std::size_t f = 0; f < faces_.size(); ++f) faces_[f].points = std::move(members[f]);
  }

  Eigen::Vector3f raw_colour(PointId i) const {
    return {float((*colors_)[i][0]), float((*colors_)[i][1]), float((*colors_)[i][2])};
  }
  Eigen::Vector3f mean_raw_colour(const std::vector<PointId>& ids) const {
    Eigen::Vector3f m = Eigen::Vector3f::Zero();
    for (PointId i : ids) m += raw_colour(i);
    return m / float(ids.size());
  }

  // The colour cue: a colour edge between neighbours i and q (never without colours).
  bool colour_edge(PointId i, PointId q) const {
    return colors_ && (colour_[i] - colour_[q]).norm() > options_.color_edge;
  }
  // Faces of clearly different mean colour stay apart (never without colours).
  bool colours_differ(const std::vector<PointId>& a, const std::vector<PointId>& b) const {
    // The raw colours: a strip along the edge has a blended smoothed colour, but not its points.
    if (!colors_ || a.empty() || b.empty()) return false;
    return (mean_raw_colour(a) - mean_raw_colour(b)).norm() > options_.color_edge;
  }

  // A face of one colour: its points' raw colours stay near their mean (a strip along a colour
  // edge, whose smoothed colours are a blend, holds points of both sides).
  bool own_colour(const std::vector<PointId>& ids) const {
    if (!colors_ || ids.empty()) return false;
    const Eigen::Vector3f mean = mean_raw_colour(ids);
    double spread = 0;
    for (PointId i : ids) spread += (raw_colour(i) - mean).norm();
    return spread / double(ids.size()) < 0.5 * options_.color_edge;
  }

  // The surface of face l; null for no face (l < 0) and for an unknown region.
  const Surface* surface_of(int l) const {
    return l >= 0 && faces_[l].surface ? &*faces_[l].surface : nullptr;
  }

  std::vector<Vec3> subset(const std::vector<PointId>& ids, bool normals) const {
    std::vector<Vec3> out;
    const std::size_t n = ids.size(), m = std::min(n, kFitPoints);
    out.reserve(m);
    for (std::size_t k = 0; k < m; ++k) {
      const PointId i = ids[k * n / m];
      out.push_back(normals ? normals_[i] : pts_[i]);
    }
    return out;
  }

  // `seed`: a small patch, where only the simple kinds are told apart; growth re-selects later.
  // `whole`: the region `ids` are the core of, whose extent judges degenerate kinds.
  std::optional<Selection> selection(const std::vector<PointId>& ids, bool seed,
                                     const std::vector<PointId>* whole = nullptr) const {
    const std::vector<Vec3> p = subset(ids, false), n = subset(ids, true);
    SelectOptions opt;
    opt.noise = noise_;
    opt.truncate_sigmas = 2.5;
    if (seed) {
      opt.kinds = {SurfaceKind::kPlane, SurfaceKind::kSphere, SurfaceKind::kCylinder};
      opt.reject_degenerate = false;
    }
    if (whole && !whole->empty()) {
      Vec3 lo = pts_[whole->front()], hi = lo;
      for (PointId i : *whole) lo = lo.cwiseMin(pts_[i]), hi = hi.cwiseMax(pts_[i]);
      opt.extent = (hi - lo).norm();
    }
    return select_surface({p, n}, opt);
  }
  std::optional<Surface> select(const std::vector<PointId>& ids, const std::vector<PointId>* whole = nullptr) const {
    const auto sel = selection(ids, false, whole);
    if (!sel) return std::nullopt;
    return sel->best.surface;
  }

  // The region without its outer rings: where a region meets a tangent neighbour (a fillet), its
  // border holds a few of the neighbour's points that bend the kind choice; its core does not.
  // Ring r (0 = the border, points with a neighbour outside) is peeled off while at least a
  // third of the region remains; rings are graph distances from outside, found breadth-first.
  std::vector<PointId> core(const std::vector<PointId>& region, int rings) {
    std::vector<char>& depth = scratch_;  // all zero between calls; 1 + ring in the region
    constexpr char kDeep = 127;           // beyond the rings counted
    rings = std::min(rings, kDeep - 2);
    for (PointId i : region) depth[i] = kDeep;
    std::vector<PointId> level = bordering(region, [&](PointId q) { return !depth[q]; });
    std::vector<std::size_t> in_ring(rings + 1, 0);
    for (int r = 0; r <= rings && !level.empty(); ++r) {
      for (PointId i : level) depth[i] = static_cast<char>(1 + r);
      in_ring[r] = level.size();
      std::vector<PointId> next;
      for (PointId i : level)
        for (PointId q : graph_.of(i))
          if (depth[q] == kDeep) {
            depth[q] = static_cast<char>(2 + r);  // claimed for the next ring
            next.push_back(q);
          }
      level = std::move(next);
    }
    for (PointId i : level) depth[i] = kDeep;  // not reached within the rings counted
    // Peel r rings while what remains (the points beyond them) is at least a third.
    int peel = 0;
    std::size_t left = region.size();
    while (peel < rings && left - in_ring[peel] >= region.size() / 3) left -= in_ring[peel++];
    std::vector<PointId> out;
    out.reserve(left);
    for (PointId i : region)
      if (depth[i] > peel) out.push_back(i);
    for (PointId i : region) depth[i] = 0;
    return out;
  }

  std::optional<Surface> refine(const Surface& s, const std::vector<PointId>& ids) const {
    const std::vector<Vec3> p = subset(ids, false);
    GeometricFitOptions opt;
    opt.max_iterations = 20;
    const auto r = refine_geometric(s, p, opt);
    if (!r) return std::nullopt;
    return r->surface;
  }

  // Drops region points the surface no longer explains (they become free again).
  void prune(std::vector<PointId>& region, const Surface& s, int id) {
    const std::vector<char> ok = accepted(s, region);
    std::size_t w = 0;
    for (std::size_t k = 0; k < region.size(); ++k) {
      if (ok[k]) region[w++] = region[k];
      else label_[region[k]] = -1;
    }
    region.resize(w);
    for (PointId i : region) label_[i] = id;
  }

  // The surface of the seed's patch (its `size` nearest free points through the graph) and the
  // patch points it accepts, or nullopt when most of the patch rejects every candidate. The
  // surface must agree with the points' normals too: under noise of a third of the patch's
  // radius a sphere bent through the noisy slab beats the plane on distances alone, its normals
  // 30-50 degrees off; the best-scoring candidate most of the patch accepts wins.
  std::optional<Surface> seed_surface(PointId seed, std::size_t size, std::vector<PointId>& patch,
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

  std::optional<SegmentFace> grow_from(PointId seed, std::vector<char>& tried) {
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
        std::optional<Surface> s2 = region.size() >= next_select ? select(core(region, core_rings_ - 1), &region) : refine(*surface, region);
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

  // Faces a and b become face a when one surface, refined from `start` over both, accepts 95%
  // of their points ...
  bool merge_if_explained(int a, int b, const Surface& start) {
    SegmentFace& fa = faces_[a];
    SegmentFace& fb = faces_[b];
    if (colours_differ(fa.points, fb.points)) return false;
    std::vector<PointId> both = fa.points;
    both.insert(both.end(), fb.points.begin(), fb.points.end());
    const auto s = refine(start, both);
    if (!s) return false;
    std::size_t ok = 0;
    for (PointId i : both) ok += within(*s, i);
    if (ok < both.size() * 95 / 100) return false;
    // ... and explains them about as well as their own surfaces do (or the noise): a cone
    // through a sphere corner and the ends of its three fillets accepts them all but misses by
    // 1.2-1.6 times as much; fragments of one surface by under 1.05 times.
    const double n = double(both.size());
    const double pooled = std::sqrt((sum_squares(*fa.surface, fa.points) + sum_squares(*fb.surface, fb.points)) / n);
    if (rms(*s, both) > 1.1 * std::max(pooled, noise_)) return false;
    fa.surface = s;
    fa.points = std::move(both);
    fb.points.clear();
    for (PointId i : fa.points) label_[i] = a;
    return true;
  }

  // Faces that one surface explains (adjacent or not) become one face.
  void merge_faces() {
    sync_points();
    bool merged = true;
    while (merged) {
      merged = false;
      for (std::size_t a = 0; a < faces_.size() && !merged; ++a)
        for (std::size_t b = a + 1; b < faces_.size() && !merged; ++b) {
          SegmentFace& fa = faces_[a];
          SegmentFace& fb = faces_[b];
          if (fa.points.empty() || fb.points.empty() || !fa.surface || !fb.surface) continue;
          // Faces of one kind; or a smaller face of a simpler kind that lies on the larger's
          // surface (a strip of a cylinder too narrow to show its curvature, fitted as a plane).
          int host = static_cast<int>(a), guest = static_cast<int>(b);
          if (kind_of(*fa.surface) != kind_of(*fb.surface)) {
            if (fb.points.size() > fa.points.size()) std::swap(host, guest);
            if (curvature_rank(kind_of(*faces_[host].surface)) <= curvature_rank(kind_of(*faces_[guest].surface))) continue;
          }
          // Cheap test first: the guest's points near the host's surface.
          std::size_t near = 0;
          const std::vector<Vec3> sample = subset(faces_[guest].points, false);
          for (const Vec3& p : sample) near += std::abs(signed_distance(*faces_[host].surface, p)) <= eps_;
          if (near < sample.size() * 8 / 10) continue;
          merged = merge_if_explained(host, guest, *faces_[host].surface);
        }
    }
  }

  // Adjacent face pairs: graph edges between them, and the summed |cosine| between their fitted
  // surfaces' normals across those edges (the points' own normals blur across any edge).
  std::map<std::pair<int, int>, std::pair<int, double>> boundary_smoothness() const {
    std::map<std::pair<int, int>, std::pair<int, double>> cross;
    for (std::size_t i = 0; i < pts_.size(); ++i) {
      const int a = label_[i];
      if (a < 0 || !faces_[a].surface) continue;
      for (PointId q : graph_.of(i)) {
        const int b = label_[q];
        if (b <= a || !faces_[b].surface) continue;
        auto& c = cross[{a, b}];
        ++c.first;
        c.second += std::abs(surface_normal(*faces_[a].surface, pts_[i]).dot(surface_normal(*faces_[b].surface, pts_[q])));
      }
    }
    return cross;
  }

  // Fragments of one small curved face, each fitted on too few points to recognise the others
  // (a fillet cut into pieces with different radii): adjacent faces that meet smoothly and
  // (their fitted normals agree across the boundary) and whose union one surface explains
  // become one face. Smallest pairs first.
  void merge_fragments() {
    sync_points();
    const std::size_t small = std::max<std::size_t>(min_face_, pts_.size() / 50);
    for (bool merged = true; merged;) {
      merged = false;
      const auto cross = boundary_smoothness();
      std::vector<std::pair<std::size_t, std::pair<int, int>>> pairs;
      for (const auto& [ab, c] : cross) {
        const std::size_t na = faces_[ab.first].points.size(), nb = faces_[ab.second].points.size();
        if (c.first < 5 || std::min(na, nb) > small || c.second / c.first < std::cos(20 * 3.14159265358979 / 180)) continue;
        pairs.push_back({std::min(na, nb), ab});
      }
      std::sort(pairs.begin(), pairs.end());
      for (const auto& [size, ab] : pairs) {
        SegmentFace& fa = faces_[ab.first];
        SegmentFace& fb = faces_[ab.second];
        if (fa.points.empty() || fb.points.empty()) continue;
        // A large face's kind is settled: a fragment joins it as that kind (a sliver of a
        // tangent sphere turns no cylinder into a torus); fragments among themselves may be any.
        const SegmentFace& larger = fa.points.size() >= fb.points.size() ? fa : fb;
        std::optional<Surface> start = larger.surface;
        if (larger.points.size() <= small) {
          std::vector<PointId> both = fa.points;
          both.insert(both.end(), fb.points.begin(), fb.points.end());
          start = select(both);
        }
        if (start && merge_if_explained(ab.first, ab.second, *start)) {
          merged = true;
          break;
        }
      }
    }
  }

  // Boundary points go to the neighbouring face that explains them best, ring after ring (a
  // region grown across a tangent edge gives its intruding points back); free points next to a
  // face that explains them join it.
  // Unknown regions (surface-less faces, present when a coarse segmentation is carried to every
  // point) neither give nor take points.
  void reassign_boundaries() {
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

  // Free points whose PCA normal is blurred by a nearby edge: the nearest adjacent face whose
  // surface passes within the tolerance takes them (growing out one ring per pass, `rings` at
  // most).
  void join_free_points(int rings = 4) {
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

  // Where two faces meet tangentially (a fillet running into a plane), points up to
  // sqrt(2 r tolerance) either side of the contact are within the tolerance of both surfaces, so
  // distance cannot place them (and growth gave many of them to whichever face reached them
  // first); the contact can. d(p) = n_b(p) - n_a(p), the difference of the two surfaces' normals
  // at p, is to first order the curvature difference times the offset from the contact, so it
  // reverses across the contact, and it carries almost no noise: it depends on where a point
  // lies along the surfaces, not on its distance from them. The band of points within twice the
  // tolerance of both surfaces (twice: points the noise pushed just past one surface's tolerance
  // would otherwise be holes in the band with a side of their own) is entered breadth-first from
  // its rim, the points just outside it within the tolerance of one surface only, whose side is
  // certain; each band point takes the side of the rim point that reached it when its d points
  // the same way as that rim point's, the other side when it points the opposite way (and when
  // that side's surface is within the tolerance). A pair whose two rims' d do not point opposite
  // ways where they meet (two planes, a sharp edge: d constant) keeps its labels.
  // Returns the faces that gained or lost points.
  std::vector<char> cut_tangent_contacts() {
    std::vector<char> changed(faces_.size(), 0);
    std::vector<char>& in = scratch_;  // all zero between calls; 1 in the band, 2 once reached
    for (const auto& [ab, c] : boundary_smoothness()) {
      const auto [a, b] = ab;
      if (c.first < 10 || c.second / c.first < std::cos(30 * std::numbers::pi / 180)) continue;
      const Surface& sa = *faces_[a].surface;
      const Surface& sb = *faces_[b].surface;
      const auto ours = [&](PointId i) { return label_[i] == a || label_[i] == b; };
      const auto within = [&](const Surface& s, PointId i, double t) { return std::abs(signed_distance(s, pts_[i])) <= t; };
      const auto near = [&](const Surface& s, PointId i) { return within(s, i, eps_); };
      const auto in_band = [&](PointId i) { return ours(i) && within(sa, i, 2 * eps_) && within(sb, i, 2 * eps_); };
      std::vector<PointId> band;
      for (std::size_t i = 0; i < pts_.size(); ++i) {
        if (!ours(static_cast<PointId>(i)) || !in_band(static_cast<PointId>(i))) continue;
        const int other = label_[i] == a ? b : a;
        for (PointId q : graph_.of(i))
          if (label_[q] == other) {
            band.push_back(static_cast<PointId>(i));
            in[i] = 1;
            break;
          }
      }
      for (std::size_t h = 0; h < band.size(); ++h)
        for (PointId q : graph_.of(band[h]))
          if (!in[q] && in_band(q)) {
            in[q] = 1;
            band.push_back(q);
          }
      const auto d = [&](PointId i) -> Vec3 {
        const Vec3 n_a = surface_normal(sa, pts_[i]);
        Vec3 n_b = surface_normal(sb, pts_[i]);
        if (n_b.dot(n_a) < 0) n_b = -n_b;
        return n_b - n_a;
      };
      // The rim, then the band breadth-first: each reached point's reference d and side.
      struct Ref {
        Vec3 d;
        int side;
      };
      std::unordered_map<PointId, Ref> ref;
      std::vector<PointId> queue;
      for (PointId i : band)
        for (PointId q : graph_.of(i))
          if (!in[q] && ours(q) && !ref.count(q) && near(sa, q) != near(sb, q)) {
            ref.emplace(q, Ref{d(q), near(sa, q) ? a : b});
            queue.push_back(q);
          }
      std::size_t opposite = 0, meetings = 0;
      for (std::size_t h = 0; h < queue.size(); ++h) {
        const Ref r = ref.at(queue[h]);
        for (PointId q : graph_.of(queue[h])) {
          if (in[q] == 1) {
            in[q] = 2;
            ref.emplace(q, r);
            queue.push_back(q);
          } else if (in[q] == 2) {
            const Ref& o = ref.at(q);
            if (o.side != r.side) ++meetings, opposite += o.d.dot(r.d) < 0;
          }
        }
      }
      for (PointId i : band) in[i] = 0;
      if (2 * opposite <= meetings) continue;
      for (PointId i : band) {
        const auto r = ref.find(i);  // a band enclosed by other faces has no rim
        if (r == ref.end()) continue;
        const int to = d(i).dot(r->second.d) >= 0 ? r->second.side : (r->second.side == a ? b : a);
        if (to == label_[i] || !near(to == a ? sa : sb, i)) continue;
        label_[i] = to;
        changed[a] = changed[b] = 1;
      }
    }
    return changed;
  }

  // The tangent cut places the contact where the two surfaces' normals agree; a fillet fitted on
  // the part of its arc that the planes left it (growth gave them the rest, as far as their
  // tolerance reaches) has too small a radius, which puts that place short of the true contact.
  // Refitting the faces on what the cut gave them and cutting again moves it out (a few rounds).
  void settle_tangent_contacts() {
    for (int round = 0; round < 4; ++round) {
      const std::vector<char> changed = cut_tangent_contacts();
      if (std::none_of(changed.begin(), changed.end(), [](char c) { return c; })) break;
      const std::vector<std::vector<PointId>> members = face_members();
      for (std::size_t f = 0; f < faces_.size(); ++f)
        if (changed[f] && faces_[f].surface && members[f].size() >= min_face_)
          if (auto s = refine(*faces_[f].surface, members[f])) faces_[f].surface = s;
    }
  }

  // A face whose points its neighbours' surfaces explain (a band along an edge where blurred
  // normals stopped the neighbours' growth) is no face: its points go to the nearest of them.
  // Smallest first, so that a dissolved band's points can settle a larger face's case.
  void dissolve_explained_faces() {
    std::vector<std::vector<PointId>> members = face_members();
    std::vector<std::size_t> order(faces_.size());
    for (std::size_t f = 0; f < order.size(); ++f) order[f] = f;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return members[a].size() < members[b].size(); });
    for (std::size_t f : order) {
      if (members[f].empty() || !faces_[f].surface) continue;
      std::vector<int> adjacent;
      for (PointId i : members[f])
        for (PointId q : graph_.of(i)) {
          const int l = label_[q];
          if (l >= 0 && l != static_cast<int>(f) && faces_[l].surface &&
              std::find(adjacent.begin(), adjacent.end(), l) == adjacent.end())
            adjacent.push_back(l);
        }
      if (adjacent.empty()) continue;
      if (own_colour(members[f]) &&
          std::all_of(adjacent.begin(), adjacent.end(), [&](int l) { return colours_differ(members[f], members[l]); }))
        continue;  // a patch of its own colour (not the blend along a colour edge)
      std::vector<int> to(members[f].size(), -1);
      std::size_t explained = 0;
      double squares = 0;  // of the explained points' distances to the neighbours taking them
      std::size_t agreeing = 0;  // explained points whose normals the neighbour accepts too
      for (std::size_t k = 0; k < members[f].size(); ++k) {
        double best = eps_;
        for (int l : adjacent) {
          const double d = std::abs(signed_distance(*faces_[l].surface, pts_[members[f][k]]));
          if (d <= best) {
            best = d;
            to[k] = l;
          }
        }
        if (to[k] >= 0) {
          ++explained;
          squares += best * best;
          agreeing += accepts(*faces_[to[k]].surface, members[f][k]);
        }
      }
      if (explained < members[f].size() * 9 / 10) continue;
      // ... about as well as its own surface does (or the noise), or with the normals too: under
      // noise of a third of a 5-mm fillet's depth the planes beside it are within the tolerance
      // everywhere, but miss its points clearly more than its own surface, and its normals by 25
      // to 45 degrees (a piece of a cone seen at a grazing angle misses more, normals agreeing).
      const double own = rms(*faces_[f].surface, members[f]);
      if (std::sqrt(squares / double(explained)) > 1.1 * std::max(own, noise_) &&
          agreeing < members[f].size() * 9 / 10)
        continue;
      for (std::size_t k = 0; k < members[f].size(); ++k) {
        const PointId i = members[f][k];
        label_[i] = to[k];
        if (to[k] >= 0) members[to[k]].push_back(i);
      }
      members[f].clear();
    }
  }

  // The kind chosen while a region grew saw points that its neighbours or the tangent cut have
  // since taken (the 6 x 12 mm end of a jaw, bent into a torus by the walls' points along its
  // edges; a fillet that had a strip of its plane), and on a core that leaves out the border
  // where a narrow band shows its shape (a 6-mm hole wall: a sphere on its middle 3 mm): with
  // its final points, all of them now, each face's kind is chosen once more and kept when the
  // new surface explains its points.
  void settle_kinds() {
    std::vector<std::vector<PointId>> members = face_members();
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      if (members[f].size() < min_face_ || !faces_[f].surface) continue;
      auto s = select(members[f]);
      // A curved face that a plane explains about as well is a plane: a few of its neighbours'
      // points along the edges of a 6 x 12 mm face bend the choice into a cylinder.
      if (s && kind_of(*s) != SurfaceKind::kPlane) {
        const std::vector<Vec3> p = subset(members[f], false);
        const auto plane = fit_plane(p);
        const double n = double(p.size());
        double curved = 0;
        for (const Vec3& x : p) curved += signed_distance(*s, x) * signed_distance(*s, x);
        if (plane && plane->rms <= 1.1 * std::max(std::sqrt(curved / n), noise_)) s = plane->surface;
      }
      if (!s || kind_of(*s) == kind_of(*faces_[f].surface)) continue;
      if (auto r = refine(*s, members[f])) s = r;
      std::size_t ok = 0;
      for (PointId i : members[f]) ok += within(*s, i);
      if (ok < members[f].size() * 9 / 10) continue;
      // A kind with more curvature must also explain the points clearly better than the old
      // kind refitted on them (a fillet whose ends reach into its sphere corners is no cone).
      if (curvature_rank(kind_of(*s)) > curvature_rank(kind_of(*faces_[f].surface))) {
        const auto old = refine(*faces_[f].surface, members[f]);
        if (old && rms(*old, members[f]) <= 1.1 * std::max(rms(*s, members[f]), noise_)) {
          faces_[f].surface = old;
          continue;
        }
      }
      faces_[f].surface = s;
      for (PointId i : members[f])
        if (!within(*s, i)) label_[i] = -1;
    }
    join_free_points();
  }

  // Two walls a few noise sigmas apart (a thin tube's inner and outer wall under noise that the
  // local fits, straddling both, read as twice what it is) grow into one face whose surface runs
  // between them. Each face is tried as two: its points split where their signed residuals'
  // two clusters (1-D 2-means) divide, each part's surface refined on it and every point given
  // to the nearer, three rounds; the split stands when the residuals about one of the two
  // surfaces fall into two clusters with a valley between them (one surface's residuals,
  // split so, stay one cluster however the halves are refitted) and each part is a face.
  void split_double_walls() {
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
        if (part[0].size() < min_face_ || part[1].size() < min_face_) a.reset();
        else a = refine(*a, part[0]), b = refine(*b, part[1]);
        if (!a || !b) break;
        for (std::size_t k = 0; k < ids.size(); ++k)
          in_b[k] = std::abs(signed_distance(*b, pts_[ids[k]])) < std::abs(signed_distance(*a, pts_[ids[k]]));
      }
      if (!a || !b) continue;
      const std::size_t nb = std::count(in_b.begin(), in_b.end(), 1);
      if (nb < min_face_ || ids.size() - nb < min_face_) continue;
      const Clusters c = two_means(residuals(*a));
      if (!(c.hi - c.lo > 0.5 * eps_) || !c.valley) continue;
      const int other = static_cast<int>(faces_.size());
      faces_.push_back(SegmentFace{b, {}, 0.0, 0.0});
      faces_[f].surface = a;
      for (std::size_t k = 0; k < ids.size(); ++k) label_[ids[k]] = in_b[k] ? other : int(f);
    }
  }

  // What no engineering surface explains (an organic shape, foliage, a random walk) is kept as
  // `unknown` faces, surface-less: the connected regions of unassigned points at least twice
  // the smallest face (the crumbs along edges stay unassigned).
  void mark_unknown_regions() {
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
        faces_.push_back(SegmentFace{std::nullopt, region, 0.0, 0.0});
      } else {
        for (PointId i : region) label_[i] = -2;  // visited, stays unassigned
      }
    }
    for (int& l : label_)
      if (l == -2) l = -1;
  }

  Segmentation finish() {
    Segmentation out;
    std::vector<int> remap(faces_.size(), -1);
    std::vector<std::vector<PointId>> members = face_members();
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      if (members[f].size() < min_face_) continue;
      remap[f] = static_cast<int>(out.faces.size());
      out.faces.push_back(SegmentFace{faces_[f].surface, std::move(members[f]), 0.0, 0.0});
    }
    out.labels.assign(pts_.size(), -1);
    out.residuals.assign(pts_.size(), 0);
    for (std::size_t i = 0; i < pts_.size(); ++i)
      if (label_[i] >= 0) out.labels[i] = remap[label_[i]];
    for (SegmentFace& f : out.faces) {
      if (!f.surface) continue;  // unknown: no residuals
      double sum = 0;
      for (PointId i : f.points) {
        const double d = signed_distance(*f.surface, pts_[i]);
        out.residuals[i] = d;
        sum += d * d;
        f.max_error = std::max(f.max_error, std::abs(d));
      }
      f.rms = std::sqrt(sum / double(f.points.size()));
    }
    return out;
  }

  const std::vector<Vec3>& pts_;
  const Neighborhoods& graph_;
  const std::vector<Vec3>& normals_;
  const SegmentOptions& options_;
  std::vector<int> label_;
  std::vector<char> scratch_;  // core()'s membership marks
  std::vector<SegmentFace> faces_;
  std::vector<PointId> order_;  // seeds, smoothest (lowest PCA variation) first
  std::chrono::steady_clock::time_point start_;
  const std::vector<Rgb>* colors_ = nullptr;  // the scan's colours, with the colour cue
  std::vector<Eigen::Vector3f> colour_;       // with the colour cue: colours averaged over each neighbourhood
  const double eps_, cos_max_, noise_;
  const std::size_t min_face_;
  const int seed_size_;
  const int core_rings_;
};

}  // namespace

Segmentation segment_by_fitting(const PointCloud& cloud, const Neighborhoods& graph,
                                const std::vector<Eigen::Vector3d>& normals, const ScanStats& stats,
                                const SegmentOptions& options, const ProgressFn& progress) {
  const std::size_t n = cloud.size();
  const double degree = graph.size() ? double(graph.ids.size()) / double(graph.size()) : 12.0;
  const Tolerances fine = derive_tolerances(n, stats.spacing, degree, stats, options);
  if (!options.coarse_points || n <= 2 * options.coarse_points)
    return Segmenter(cloud, graph, normals, fine, options).run(progress);
  // The subsample is segmented with the scan's own distance, angle and noise, with its sizes
  // (seed patches, the smallest face, border rings) in its own points.
  const CoarseGraph coarse = coarsen(graph, (n + options.coarse_points - 1) / options.coarse_points);
  const std::size_t m = coarse.points.size();
  PointCloud sub;
  std::vector<Eigen::Vector3d> sub_normals;
  sub.positions.reserve(m);
  sub_normals.reserve(m);
  for (PointId i : coarse.points) {
    sub.positions.push_back(cloud.positions[i]);
    sub_normals.push_back(normals[i]);
    if (cloud.has_colors()) sub.colors.push_back(cloud.colors[i]);
  }
  SegmentOptions sub_options = options;
  if (options.min_face_points) sub_options.min_face_points = std::max<std::size_t>(10, *options.min_face_points * m / n);
  const double sub_degree = m ? double(coarse.graph.ids.size()) / double(m) : 12.0;
  Tolerances t = derive_tolerances(m, stats.spacing * std::sqrt(double(n) / double(m)), sub_degree, stats, sub_options);
  t.eps = fine.eps;
  t.cos_max = fine.cos_max;
  t.noise = fine.noise;
  const Segmentation s = Segmenter(sub, coarse.graph, sub_normals, t, sub_options).run(progress);
  return Segmenter(cloud, graph, normals, fine, options).refine_from(s, coarse.cell);
}

}  // namespace c2c
