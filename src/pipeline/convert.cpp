#include "c2c/pipeline/convert.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <map>

#include "c2c/brep/patches.h"
#include "c2c/core/stopwatch.h"
#include "c2c/neigh/knn_index.h"
#include "c2c/neigh/neighborhoods.h"
#include "c2c/neigh/normals.h"

namespace c2c {

namespace {

// Face pairs that share graph edges, with at least a few of them (boundary points whose
// neighbours belong to the other face).
std::vector<std::pair<int, int>> face_adjacency(const Neighborhoods& graph,
                                                const std::vector<int>& labels) {
  std::map<std::pair<int, int>, int> count;
  for (std::size_t i = 0; i < graph.size(); ++i) {
    const int a = labels[i];
    if (a < 0) continue;
    for (PointId j : graph.of(i)) {
      const int b = labels[j];
      if (b > a) ++count[{a, b}];
    }
  }
  std::vector<std::pair<int, int>> out;
  for (const auto& [ab, n] : count)
    if (n >= 3) out.push_back(ab);
  return out;
}

// Outward normals per point: the file's, or PCA normals (`pca`, when the kNN pass gave them)
// oriented toward the scanner (organised grids) or by MST propagation with the overall sense
// pointing away from the centroid.
std::vector<Eigen::Vector3d> oriented_normals(const PointCloud& cloud, const Neighborhoods& graph,
                                              const KnnIndex& index, const ScanStats& stats,
                                              bool reestimate, std::vector<Eigen::Vector3d> pca,
                                              const ProgressFn& progress) {
  if (cloud.has_normals() && !reestimate) return scan_normals(cloud, graph);
  const int kn = normal_neighbours(stats);
  std::vector<Eigen::Vector3d> n = !pca.empty() ? std::move(pca)
                                   : kn <= 12 || cloud.size() <= std::size_t(kn)
                                       ? estimate_normals(cloud.positions, graph, nullptr, progress)
                                       : estimate_normals(cloud.positions, index, kn, progress);
  if (cloud.grid || cloud.sensor_origin) {
    orient_normals_toward(cloud.positions, cloud.sensor_origin.value_or(Eigen::Vector3d::Zero()),
                          n);
    return n;
  }
  orient_normals_mst(cloud.positions, graph, n, progress);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : cloud.positions) c += p;
  c /= static_cast<double>(cloud.size());
  double out = 0;
  for (std::size_t i = 0; i < n.size(); ++i) out += n[i].dot(cloud.positions[i] - c);
  if (out < 0)
    for (auto& v : n) v = -v;
  return n;
}

std::string too_partial(double inferred, double allowed) {
  return "the scan covers too little of the part: " + std::to_string(std::lround(100 * inferred)) +
         "% of a closed solid's area would be inferred (at most " +
         std::to_string(std::lround(100 * allowed)) + "% allowed)";
}

bool usable(const SolidResult& s) { return !s.shape.is_null() && s.closed && s.valid; }

double inferred_fraction(const SolidResult& s) {
  double all = 0, inferred = 0;
  for (const SolidResultFace& f : s.faces) {
    all += f.area;
    if (f.inferred) inferred += f.area;
  }
  return all > 0 ? inferred / all : 1;
}

// Candidate faces for what the scan did not see: the six planes that bound the points in the
// part's own frame (its largest plane's normal, the direction most perpendicular to it among
// the other planes and axes, and their cross product), where no fitted plane already bounds.
std::vector<Plane> closing_planes(const std::vector<Surface>& surfaces,
                                  const std::vector<std::size_t>& sizes,
                                  const std::vector<Eigen::Vector3d>& points, double diagonal) {
  // Plane normals and cylinder axes; the first direction is the largest plane's normal (the
  // largest cylinder's axis when there is no plane).
  std::vector<Eigen::Vector3d> dirs;
  std::size_t most_plane = 0, most_cylinder = 0;
  Eigen::Vector3d plane_dir = Eigen::Vector3d::Zero(), cylinder_dir = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < surfaces.size(); ++i)
    if (const auto* p = std::get_if<Plane>(&surfaces[i])) {
      dirs.push_back(p->normal);
      if (sizes[i] > most_plane) most_plane = sizes[i], plane_dir = p->normal;
    } else if (const auto* c = std::get_if<Cylinder>(&surfaces[i])) {
      dirs.push_back(c->axis_dir);
      if (sizes[i] > most_cylinder) most_cylinder = sizes[i], cylinder_dir = c->axis_dir;
    }
  const Eigen::Vector3d d1 = plane_dir.isZero() ? cylinder_dir : plane_dir;
  if (d1.isZero()) return {};
  const double near_square = std::sin(5 * 3.14159265358979 / 180);
  Eigen::Vector3d d2, d3;
  orthonormal_frame(d1, d2, d3);
  double best = near_square;
  for (const Eigen::Vector3d& d : dirs)
    if (std::abs(d.dot(d1)) < best) {
      best = std::abs(d.dot(d1));
      d2 = (d - d.dot(d1) * d1).normalized();
    }
  d3 = d1.cross(d2);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p;
  c /= static_cast<double>(points.size());
  std::vector<Plane> out;
  for (const Eigen::Vector3d& axis : {d1, d2, d3})
    for (double sense : {1.0, -1.0}) {
      const Eigen::Vector3d n = sense * axis;
      double far = -1e300;
      for (const auto& p : points) far = std::max(far, n.dot(p));
      bool bounded = false;
      for (const Surface& s : surfaces)
        if (const auto* p = std::get_if<Plane>(&s))
          bounded = bounded || (std::abs(p->normal.dot(n)) > std::cos(5 * 3.14159265358979 / 180) &&
                                std::abs(n.dot(p->point) - far) < 0.02 * diagonal);
      if (!bounded) out.push_back({c + (far - n.dot(c)) * n, n});
    }
  return out;
}

// Per-point results of a conversion of the points in `order` back to the input's order.
void restore_order(ConvertResult& r, const std::vector<PointId>& order) {
  auto restore = [&order](auto& v) {
    if (v.empty()) return;
    auto out = v;
    for (std::size_t k = 0; k < order.size(); ++k) out[order[k]] = v[k];
    v = std::move(out);
  };
  restore(r.normals);
  restore(r.segmentation.labels);
  restore(r.segmentation.residuals);
  for (SegmentFace& f : r.segmentation.faces) {
    for (PointId& i : f.points) i = order[i];
    std::sort(f.points.begin(), f.points.end());
  }
}

}  // namespace

ConvertResult convert_scan(const PointCloud& input, const ConvertOptions& opt,
                           const ProgressFn& progress) {
  ConvertResult r;
  Stopwatch clock;
  // Every stage runs on the points in Z-order, where neighbours sit near each other in memory
  // (on a 1M-point scan the neighbourhoods, normals and segmentation take 1.6 s less); the
  // per-point results go back to the input's order at the end.
  const std::vector<PointId> order = spatial_order(input.positions);
  const PointCloud cloud = permuted(input, order);
  const KnnIndex index(cloud.positions);
  r.stats = compute_scan_stats(cloud.positions, index);
  // Unorganised points that need PCA normals over more neighbours than the graph has get both
  // from one pass over the k-d tree (then "neighbourhoods" holds the PCA too).
  const KnnGraphOptions graph_options{.k = 12, .symmetric = true};
  const int kn = normal_neighbours(r.stats);
  const bool pca_in_pass = !cloud.grid && (!cloud.has_normals() || opt.reestimate_normals) &&
                           kn > graph_options.k && cloud.size() > std::size_t(kn);
  Neighborhoods graph;
  std::vector<Eigen::Vector3d> pca;
  if (cloud.grid)
    graph = grid_graph(cloud);
  else if (pca_in_pass)
    pca = estimate_normals(cloud.positions, index, kn, progress, &graph, graph_options);
  else
    graph = knn_graph(cloud.positions, index, graph_options, progress);
  r.timings.emplace_back("neighbourhoods", clock.lap());
  r.normals = oriented_normals(cloud, graph, index, r.stats, opt.reestimate_normals, std::move(pca),
                               progress);
  r.timings.emplace_back("normals", clock.lap());
  SegmentOptions segment = opt.segment;
  const bool pca_normals = !cloud.has_normals() || opt.reestimate_normals;
  if (pca_normals && !segment.normal_neighbours && kn > 12 && cloud.size() > std::size_t(kn))
    segment.normal_neighbours = kn;  // as oriented_normals estimated them
  r.segmentation = segment_by_fitting(cloud, graph, r.normals, r.stats, segment, progress);
  r.timings.emplace_back("segmentation", clock.lap());
  const Segmentation& seg = r.segmentation;

  // Faces with a surface take part; "unknown" regions keep their points but no geometry.
  std::vector<int> known;
  std::vector<std::vector<Eigen::Vector3d>> pts(seg.faces.size());
  for (std::size_t f = 0; f < seg.faces.size(); ++f) {
    for (PointId i : seg.faces[f].points) pts[f].push_back(cloud.positions[i]);
    if (seg.faces[f].surface) known.push_back(static_cast<int>(f));
  }
  std::vector<SnapFace> snap_in;
  for (int f : known) snap_in.push_back({*seg.faces[f].surface, pts[f]});
  std::vector<int> local(seg.faces.size(), -1);
  for (std::size_t k = 0; k < known.size(); ++k) local[known[k]] = static_cast<int>(k);
  SnapOptions so;
  so.noise = std::max(r.stats.noise, 1e-6 * r.stats.bbox.diagonal());
  for (auto [a, b] : face_adjacency(graph, seg.labels))
    if (local[a] >= 0 && local[b] >= 0) so.adjacent.emplace_back(local[a], local[b]);
  // Stages after segmentation share what is left of the time limit (else their own defaults).
  const auto started = std::chrono::steady_clock::now();
  double spent = 0;
  for (const auto& [stage, s] : r.timings) spent += s;
  auto remaining = [&](double fallback) {
    if (opt.segment.time_limit_s <= 0) return fallback;
    const double now =
        spent + std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return std::max(0.1, opt.segment.time_limit_s - now);
  };
  // A scan that engineering surfaces mostly do not explain (foliage, a random walk) is no part.
  std::size_t assigned = 0;  // to faces with a surface: unknown regions explain nothing
  for (int l : seg.labels) assigned += l >= 0 && seg.faces[l].surface;
  const double explained =
      static_cast<double>(assigned) / std::max<std::size_t>(1, seg.labels.size());
  const bool part = explained >= 0.5;
  so.time_limit_s = remaining(so.time_limit_s);
  if (opt.snap && part) {
    r.snap = snap_relations(snap_in, so);
  } else {
    for (std::size_t k = 0; k < snap_in.size(); ++k) {
      r.snap.surfaces.push_back(snap_in[k].surface);
      r.snap.rms_before.push_back(seg.faces[known[k]].rms);
      r.snap.rms_after.push_back(seg.faces[known[k]].rms);
    }
  }
  r.timings.emplace_back("snapping", clock.lap());

  r.face_area.assign(seg.faces.size(), 0);
  r.face_inferred.assign(seg.faces.size(), false);
  std::vector<Plane> closing;
  if (opt.solid && !known.empty() && !part)
    r.solid.note = "only " + std::to_string(std::lround(100 * explained)) +
                   "% of the points lie on engineering surfaces: no solid is attempted";
  if (opt.solid && !known.empty() && part) {
    // Each point's normal, made consistent over its face: the face's majority sense along the
    // fitted surface's normal, applied to the exact surface normal (robust to local flips).
    std::vector<SolidFace> sf;
    for (std::size_t k = 0; k < known.size(); ++k) {
      const SegmentFace& face = seg.faces[known[k]];
      SolidFace s{r.snap.surfaces[k], pts[known[k]], {}};
      double sense = 0;
      for (std::size_t j = 0; j < face.points.size(); ++j)
        sense += surface_normal(s.surface, s.points[j]).dot(r.normals[face.points[j]]);
      for (const auto& p : s.points)
        s.normals.push_back((sense >= 0 ? 1 : -1) * surface_normal(s.surface, p));
      sf.push_back(std::move(s));
    }
    // Every attempt at the solid shares one budget.
    const double solid_budget = remaining(opt.solid_time_limit_s);
    const auto solid_start = std::chrono::steady_clock::now();
    auto solid_left = [&] {
      return std::max(0.1, solid_budget - std::chrono::duration<double>(
                                              std::chrono::steady_clock::now() - solid_start)
                                              .count());
    };
    SolidOptions sopt;
    sopt.time_limit_s = solid_budget;
    // Points per unit area for Poisson-like sampling at the measured median spacing.
    sopt.density = std::log(2.0) / (3.14159265358979 * r.stats.spacing * r.stats.spacing);
    r.solid = build_solid(sf, sopt);
    if (usable(r.solid) && inferred_fraction(r.solid) > opt.max_inferred_area) {
      r.solid.note = too_partial(inferred_fraction(r.solid), opt.max_inferred_area);
      r.solid.shape = Shape();
    }
    // A solid that leaves seen faces out explains the scan badly: what the scan did not see may
    // close it better, with planes bounding the points in the part's frame. Not for a single
    // range image, which shows one side of the part: its back is not there to infer.
    if (cloud.grid && !usable(r.solid) && r.solid.note.empty())
      r.solid.note =
          "a single range image shows one side of the part: no closed solid is supported";
    if (!cloud.grid && (!usable(r.solid) || r.solid.explained < 0.95)) {
      std::vector<std::size_t> sizes;
      for (int f : known) sizes.push_back(seg.faces[f].points.size());
      closing = closing_planes(r.snap.surfaces, sizes, cloud.positions, r.stats.bbox.diagonal());
      for (const Plane& p : closing) sf.push_back({p, {}, {}});
      // Seen faces must reach the closing planes; spanning the whole box multiplies the cells,
      // which only small face sets afford.
      sopt.span_box = sf.size() <= 20;
      if (r.solid.unify_failed) sopt.unify_time_limit_s = 0;
      sopt.time_limit_s = solid_left();
      SolidResult retry = closing.empty() ? SolidResult{} : build_solid(sf, sopt);
      const double inferred = inferred_fraction(retry);
      const bool better =
          usable(retry) && (!usable(r.solid) || retry.explained > r.solid.explained + 0.02);
      if (better && inferred <= opt.max_inferred_area) {
        r.solid = std::move(retry);
      } else {
        if (better) r.solid.note = too_partial(inferred, opt.max_inferred_area);
        closing.clear();
      }
    }
    // A closed solid that most of the scan's surface points are not on is the wrong model.
    if (usable(r.solid) &&
        r.solid.explained < (cloud.grid ? opt.min_explained_one_view : opt.min_explained)) {
      r.solid.note = "no closed solid explains the scan: the best one has only " +
                     std::to_string(std::lround(100 * r.solid.explained)) +
                     "% of the points on its faces";
      r.solid.shape = Shape();
      closing.clear();
    }
    r.timings.emplace_back("solid", clock.lap());
  }
  if (usable(r.solid)) {
    r.model = r.solid.shape;
    // Report ids: the segmentation's faces, then the closing planes the solid uses.
    std::vector<int> id(known.begin(), known.end());
    for (std::size_t c = 0; c < closing.size(); ++c) {
      double area = 0;
      for (const SolidResultFace& f : r.solid.faces)
        if (f.source == static_cast<int>(known.size() + c)) area += f.area;
      id.push_back(area > 0 ? static_cast<int>(r.face_area.size()) : -1);
      if (area > 0) {
        r.inferred_faces.push_back(closing[c]);
        r.face_area.push_back(0);
        r.face_inferred.push_back(true);
      }
    }
    for (const SolidResultFace& f : r.solid.faces) {
      r.model_face_ids.push_back(f.source >= 0 ? id[f.source] : -1);
      if (f.source < 0) continue;
      const int face = id[f.source];
      r.face_area[face] += f.area;
      r.face_inferred[face] = r.face_inferred[face] || f.inferred;
    }
    for (SolidEdge e : r.solid.edges) {
      e.face_a = e.face_a >= 0 ? id[e.face_a] : -1;
      e.face_b = e.face_b >= 0 ? id[e.face_b] : -1;
      r.edges.push_back(e);
    }
  } else {
    r.note = !r.solid.note.empty() ? r.solid.note
             : !opt.solid          ? "solid construction was not asked for"
                                   : "the solid built was not valid and closed";
    const PatchResult patches = build_patches(r.snap.surfaces, [&] {
      std::vector<std::vector<Eigen::Vector3d>> v;
      for (int f : known) v.push_back(pts[f]);
      return v;
    }());
    r.model = patches.shape;
    for (std::size_t k = 0; k < known.size(); ++k) {
      r.face_area[known[k]] = patches.areas[k];
      if (patches.areas[k] > 0) r.model_face_ids.push_back(known[k]);
      // Each patch is bounded by its points' outline: one approximate boundary per face.
      if (patches.areas[k] > 0) r.edges.push_back({known[k], -1, EdgeKind::kApproximate, 0});
    }
    r.timings.emplace_back("patches", clock.lap());
  }
  restore_order(r, order);
  return r;
}

report::ConversionReport conversion_report(const ConvertResult& r) {
  report::ConversionReport rep;
  rep.points = r.segmentation.labels.size();
  rep.spacing = r.stats.spacing;
  rep.noise = r.stats.noise;
  const Segmentation& seg = r.segmentation;
  std::vector<int> known_index(seg.faces.size(), -1);
  int k = 0;
  for (std::size_t f = 0; f < seg.faces.size(); ++f)
    if (seg.faces[f].surface) known_index[f] = k++;
  std::vector<int> face_of_known;
  for (std::size_t f = 0; f < seg.faces.size(); ++f)
    if (seg.faces[f].surface) face_of_known.push_back(static_cast<int>(f));
  for (std::size_t f = 0; f < seg.faces.size(); ++f) {
    const SegmentFace& sf = seg.faces[f];
    const int kk = known_index[f];
    report::ReportFace rf;
    if (kk >= 0 && kk < static_cast<int>(r.snap.surfaces.size())) rf.surface = r.snap.surfaces[kk];
    rf.points = sf.points.size();
    rf.rms = sf.rms;
    rf.max_error = sf.max_error;
    rf.area = r.face_area[f];
    rf.inferred = r.face_inferred[f];
    rep.faces.push_back(rf);
  }
  for (std::size_t c = 0; c < r.inferred_faces.size(); ++c) {
    report::ReportFace rf;
    rf.surface = r.inferred_faces[c];
    rf.area = r.face_area[seg.faces.size() + c];
    rf.inferred = true;
    rep.faces.push_back(rf);
  }
  for (const Relation& rel : r.snap.relations) {
    double change = 0;
    for (int i : {rel.a, rel.b})
      if (i >= 0 && i < static_cast<int>(r.snap.rms_after.size()))
        change = std::max(change, r.snap.rms_after[i] - r.snap.rms_before[i]);
    rep.relations.push_back(
        {relation_name(rel.kind), face_of_known[rel.a], face_of_known[rel.b], change});
  }
  for (const SolidEdge& e : r.edges)
    rep.edges.push_back({e.face_a, e.face_b, edge_kind_name(e.kind), e.length});
  const MassProperties m = r.note.empty() ? r.solid.mass : mass_properties(r.model);
  rep.solid.closed = r.note.empty() && r.solid.closed;
  rep.solid.valid = r.model.summary().valid;
  rep.solid.volume = rep.solid.closed ? m.volume : 0;
  rep.solid.area = m.area;
  rep.solid.centroid = m.centroid;
  rep.solid.principal_moments = m.principal_moments;
  rep.solid.repair = r.solid.repair;
  rep.solid.note = r.note;
  rep.timings = r.timings;
  rep.model_faces = r.model_face_ids;
  return rep;
}

}  // namespace c2c
