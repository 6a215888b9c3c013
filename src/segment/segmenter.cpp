// The segmenter's engine: construction, the order of the stages (run, refine_from), kind
// selection and refits on a face's points, and the result.
#include "segmenter.h"

#include "c2c/fit/bspline.h"

namespace c2c::segment_detail {

Tolerances derive_tolerances(std::size_t n, double spacing, double normal_neighbours,
                             const ScanStats& stats, const SegmentOptions& options) {
  Tolerances t;
  spacing = std::max(spacing, 1e-300);
  t.eps = options.tolerance.value_or(std::max(kToleranceSigmas * stats.noise, 0.2 * spacing));
  // PCA normals over k neighbours in a disc of radius R ~ spacing sqrt(k / pi) tilt by about
  // 2 sigma / (R sqrt(k)) under noise sigma: the angle tolerance is at least three times that,
  // with k the neighbours the normals were estimated over (64 at 1% noise: 25 degrees, where
  // the graph's 12 would allow 75 and a 4-mm chamfer under 0.7-mm noise would join the faces
  // beside it).
  const double k =
      options.normal_neighbours ? double(*options.normal_neighbours) : normal_neighbours;
  const double radius = spacing * std::sqrt(k / std::numbers::pi);
  const double normal_noise = std::atan(2 * stats.noise / (radius * std::sqrt(k)));
  const double angle =
      std::clamp(std::max(options.max_angle_deg * std::numbers::pi / 180, 3 * normal_noise), 0.0,
                 75 * std::numbers::pi / 180);
  t.cos_max = std::cos(angle);
  t.min_face = options.min_face_points.value_or(default_min_face_points(n));
  t.noise = std::max(stats.noise, 0.05 * spacing);
  t.random_noise = t.noise;
  const double r = 5 * stats.noise / spacing;
  t.core_rings = static_cast<int>(std::clamp(std::ceil(1.5 * t.eps / spacing), 3.0, 20.0));
  t.seed_size = options.seed_size.value_or(
      static_cast<int>(std::clamp(std::numbers::pi * r * r, 30.0, 2000.0)));
  return t;
}

Segmenter::Segmenter(const PointCloud& cloud, const Neighborhoods& graph,
                     const std::vector<Vec3>& normals, const Tolerances& tolerances,
                     const SegmentOptions& options)
    : pts_(cloud.positions),
      graph_(graph),
      normals_(normals),
      options_(options),
      label_(cloud.size(), -1),
      scratch_(cloud.size(), 0),
      eps_(tolerances.eps),
      cos_max_(tolerances.cos_max),
      noise_(tolerances.noise),
      random_noise_(tolerances.random_noise),
      min_face_(tolerances.min_face),
      seed_size_(tolerances.seed_size),
      core_rings_(tolerances.core_rings) {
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

Segmentation Segmenter::run(const ProgressFn& progress) {
  deadline_ = Deadline::limit(options_.time_limit_s);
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
  merge_free_form();
  split_double_walls();
  mark_unknown_regions();
  report_progress(progress, "segmenting", 1.0);
  return finish();
}

Segmentation Segmenter::refine_from(const Segmentation& coarse, const std::vector<PointId>& cell) {
  for (const SegmentFace& f : coarse.faces)
    faces_.push_back(SegmentFace{f.surface, {}, 0.0, 0.0, f.kind_rule});
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pts_.size(), 4096), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const int l = coarse.labels[cell[i]];
      const bool keep =
          l >= 0 && (!faces_[l].surface || accepts(*faces_[l].surface, static_cast<PointId>(i)));
      label_[i] = keep ? l : -1;
    }
  });
  reassign_boundaries();
  mark_unknown_regions();
  return finish();
}

std::optional<Selection> Segmenter::selection(const std::vector<PointId>& ids, bool seed,
                                              const std::vector<PointId>* whole) const {
  const std::vector<Vec3> p = subset(ids, false), n = subset(ids, true);
  SelectOptions opt;
  opt.noise = noise_;
  opt.truncate_sigmas = 2.5;
  if (seed) {
    opt.kinds = {SurfaceKind::kPlane, SurfaceKind::kSphere, SurfaceKind::kCylinder};
    opt.reject_degenerate = false;
  }
  if (whole && !whole->empty()) opt.extent = extent_of(*whole);
  return select_surface({p, n}, opt);
}

std::optional<Surface> Segmenter::select(const std::vector<PointId>& ids,
                                         const std::vector<PointId>* whole) const {
  const auto sel = selection(ids, false, whole);
  if (!sel) return std::nullopt;
  return sel->best.surface;
}

std::vector<PointId> Segmenter::core(const std::vector<PointId>& region, int rings) {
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

std::optional<Surface> Segmenter::refine(const Surface& s, const std::vector<PointId>& ids) const {
  const std::vector<Vec3> p = subset(ids, false);
  GeometricFitOptions opt;
  opt.max_iterations = 20;
  const auto r = refine_geometric(s, p, opt);
  if (!r) return std::nullopt;
  // A refit may not drift into a surface no designer would draw for these points (a cone past
  // 80 degrees, a torus into a spindle) that it did not start from.
  const double extent = extent_of(ids);
  if (degenerate_for(r->surface, extent) && !degenerate_for(s, extent)) return std::nullopt;
  return r->surface;
}

void Segmenter::prune(std::vector<PointId>& region, const Surface& s, int id) {
  const std::vector<char> ok = accepted(s, region);
  std::size_t w = 0;
  for (std::size_t k = 0; k < region.size(); ++k) {
    if (ok[k])
      region[w++] = region[k];
    else
      label_[region[k]] = -1;
  }
  region.resize(w);
  for (PointId i : region) label_[i] = id;
}

Segmentation Segmenter::finish() {
  Segmentation out;
  std::vector<int> remap(faces_.size(), -1);
  std::vector<std::vector<PointId>> members = face_members();
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    if (members[f].size() < min_face_) continue;
    remap[f] = static_cast<int>(out.faces.size());
    out.faces.push_back(
        SegmentFace{faces_[f].surface, std::move(members[f]), 0.0, 0.0, faces_[f].kind_rule});
  }
  // An unknown region that one B-spline explains within the noise becomes a free-form face;
  // rough regions stay unknown, and so do small ones, too few points for even one bicubic patch
  // to be told from the noise.
  BSplineFitOptions free_form;
  free_form.noise = noise_;
  for (SegmentFace& f : out.faces) {
    if (f.surface || f.points.size() < kFreeFormMinPoints) continue;
    const auto r = fit_bspline(subset(f.points, false), free_form);
    if (r && r->rms <= kFreeFormSigmas * noise_) {
      f.surface = r->surface;
      f.kind_rule = "a B-spline: no analytic kind explains the points, it does within the noise";
    }
  }
  out.labels.assign(pts_.size(), -1);
  out.residuals.assign(pts_.size(), 0);
  for (std::size_t i = 0; i < pts_.size(); ++i)
    if (label_[i] >= 0) out.labels[i] = remap[label_[i]];
  for (SegmentFace& f : out.faces) {
    if (!f.surface) continue;  // unknown: no residuals
    for (PointId i : f.points) out.residuals[i] = signed_distance(*f.surface, pts_[i]);
    set_face_errors(f, out.residuals);
  }
  return out;
}

}  // namespace c2c::segment_detail
