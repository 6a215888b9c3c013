#include "c2c/pipeline/convert.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "c2c/brep/closure.h"
#include "c2c/brep/patches.h"
#include "c2c/core/deadline.h"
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

// The faces with a surface (segmentation ids in `known`) snapped to exact relations, into r's
// faces and relations; `snap` false keeps the fits as they are.
void snap_faces(ConvertResult& r, const std::vector<int>& known,
                const std::vector<std::vector<Eigen::Vector3d>>& pts, const Neighborhoods& graph,
                bool snap, double time_limit_s) {
  const Segmentation& seg = r.segmentation;
  std::vector<SnapFace> in;
  for (int f : known) in.push_back({*seg.faces[f].surface, pts[f]});
  std::vector<int> local(seg.faces.size(), -1);
  for (std::size_t k = 0; k < known.size(); ++k) local[known[k]] = static_cast<int>(k);
  SnapOptions so;
  so.noise = std::max(seg.noise, 1e-6 * r.stats.bbox.diagonal());
  for (auto [a, b] : face_adjacency(graph, seg.labels))
    if (local[a] >= 0 && local[b] >= 0) so.adjacent.emplace_back(local[a], local[b]);
  so.time_limit_s = time_limit_s;
  r.faces.assign(seg.faces.size(), {});
  for (std::size_t k = 0; k < known.size(); ++k) {
    ConvertFace& face = r.faces[known[k]];
    face.surface = in[k].surface;
    face.rms_before = face.rms_after = seg.faces[known[k]].rms;
  }
  if (!snap) return;
  SnapResult s = snap_relations(in, so);
  for (std::size_t k = 0; k < known.size(); ++k) {
    ConvertFace& face = r.faces[known[k]];
    face.surface = s.surfaces[k];
    face.rms_before = s.rms_before[k];
    face.rms_after = s.rms_after[k];
  }
  auto to_faces = [&known](std::vector<Relation> v) {
    for (Relation& x : v) x.a = known[x.a], x.b = known[x.b];
    return v;
  };
  r.relations = to_faces(std::move(s.relations));
  r.dropped = to_faces(std::move(s.dropped));
}

// The faces with a surface as the solid takes them. Each point's normal is made consistent over
// its face: the face's majority sense along the fitted surface's normal, applied to the exact
// surface normal (robust to local flips).
std::vector<SolidFace> solid_faces(const ConvertResult& r, const std::vector<int>& known,
                                   const std::vector<std::vector<Eigen::Vector3d>>& pts) {
  std::vector<SolidFace> out;
  for (int f : known) {
    SolidFace s{*r.faces[f].surface, pts[f], {}};
    const std::vector<PointId>& ids = r.segmentation.faces[f].points;
    double sense = 0;
    for (std::size_t j = 0; j < ids.size(); ++j)
      sense += surface_normal(s.surface, s.points[j]).dot(r.normals[ids[j]]);
    for (const auto& p : s.points)
      s.normals.push_back((sense >= 0 ? 1 : -1) * surface_normal(s.surface, p));
    out.push_back(std::move(s));
  }
  return out;
}

// The closure's solid as the model: its faces and edges in face ids (the closing planes it uses
// become faces after the segmentation's).
void model_from_solid(ConvertResult& r, const std::vector<int>& known,
                      const std::vector<Plane>& closing) {
  std::vector<int> id(known.begin(), known.end());  // face id of each solid source
  for (std::size_t c = 0; c < closing.size(); ++c) {
    double area = 0;
    for (const SolidResultFace& f : r.solid.faces)
      if (f.source == static_cast<int>(known.size() + c)) area += f.area;
    id.push_back(area > 0 ? static_cast<int>(r.faces.size()) : -1);
    if (area > 0) r.faces.push_back({closing[c], 0, 0, 0, true});
  }
  auto face_id = [&id](int source) {
    return source >= 0 && source < static_cast<int>(id.size()) ? id[source] : -1;
  };
  r.model = r.solid.shape;
  for (SolidResultFace& f : r.solid.faces) {
    f.source = face_id(f.source);
    r.model_face_ids.push_back(f.source);
    if (f.source < 0) continue;
    r.faces[f.source].area += f.area;
    r.faces[f.source].inferred = r.faces[f.source].inferred || f.inferred;
  }
  r.edges = std::move(r.solid.edges);
  r.solid.edges.clear();
  for (SolidEdge& e : r.edges) e.face_a = face_id(e.face_a), e.face_b = face_id(e.face_b);
}

// Where no solid is kept: each face with a surface trimmed to its points' outline, one
// approximate boundary each.
void model_from_patches(ConvertResult& r, const std::vector<int>& known,
                        const std::vector<std::vector<Eigen::Vector3d>>& pts) {
  std::vector<Surface> surfaces;
  std::vector<std::vector<Eigen::Vector3d>> points;
  for (int f : known) {
    surfaces.push_back(*r.faces[f].surface);
    points.push_back(pts[f]);
  }
  const PatchResult patches = build_patches(surfaces, points);
  r.model = patches.shape;
  for (std::size_t k = 0; k < known.size(); ++k) {
    r.faces[known[k]].area = patches.areas[k];
    if (!(patches.areas[k] > 0)) continue;
    r.model_face_ids.push_back(known[k]);
    r.edges.push_back({known[k], -1, EdgeKind::kApproximate, 0});
  }
}

}  // namespace

std::vector<std::optional<Surface>> ConvertResult::label_surfaces() const {
  std::vector<std::optional<Surface>> out;
  for (std::size_t f = 0; f < segmentation.faces.size(); ++f) out.push_back(faces[f].surface);
  return out;
}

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
  // Stages after segmentation share what is left of the time limit (else their own defaults).
  double spent = 0;
  for (const auto& [stage, s] : r.timings) spent += s;
  const Deadline deadline =
      opt.segment.time_limit_s > 0 ? Deadline::after(opt.segment.time_limit_s - spent) : Deadline();
  auto remaining = [&](double fallback) {
    return deadline.limited() ? deadline.option_left(0.1) : fallback;
  };
  // A scan that engineering surfaces mostly do not explain (foliage, a random walk) is no part.
  std::size_t assigned = 0;  // to faces with a surface: unknown regions explain nothing
  for (int l : seg.labels) assigned += l >= 0 && seg.faces[l].surface;
  const double explained =
      static_cast<double>(assigned) / std::max<std::size_t>(1, seg.labels.size());
  const bool part = explained >= 0.5;
  snap_faces(r, known, pts, graph, opt.snap && part, remaining(SnapOptions{}.time_limit_s));
  r.timings.emplace_back("snapping", clock.lap());

  std::vector<Plane> closing;
  bool closed = false;
  if (opt.solid && !known.empty() && !part)
    r.solid.note = "only " + std::to_string(std::lround(100 * explained)) +
                   "% of the points lie on engineering surfaces: no solid is attempted";
  if (opt.solid && !known.empty() && part) {
    ClosureOptions co = opt.closure;
    co.solid.time_limit_s = remaining(opt.closure.solid.time_limit_s);
    // Points per unit area for Poisson-like sampling at the measured median spacing.
    co.solid.density = std::log(2.0) / (std::numbers::pi * r.stats.spacing * r.stats.spacing);
    co.one_view = static_cast<bool>(cloud.grid);
    Closure c = close_solid(solid_faces(r, known, pts), cloud.positions, co);
    closed = c.outcome == ClosureOutcome::kClosed;
    r.solid = std::move(c.solid);
    closing = std::move(c.closing);
    r.timings.emplace_back("solid", clock.lap());
  }
  if (closed) {
    model_from_solid(r, known, closing);
  } else {
    r.note = !r.solid.note.empty() ? r.solid.note
             : !opt.solid          ? "solid construction was not asked for"
                                   : "the solid built was not valid and closed";
    model_from_patches(r, known, pts);
    r.timings.emplace_back("patches", clock.lap());
  }
  restore_order(r, order);
  return r;
}

report::ConversionReport conversion_report(const ConvertResult& r) {
  report::ConversionReport rep;
  rep.points = r.segmentation.labels.size();
  rep.spacing = r.stats.spacing;
  rep.noise = r.segmentation.noise;
  const Segmentation& seg = r.segmentation;
  for (std::size_t f = 0; f < r.faces.size(); ++f) {
    report::ReportFace rf;
    rf.surface = r.faces[f].surface;
    if (f < seg.faces.size()) {
      rf.points = seg.faces[f].points.size();
      rf.rms = seg.faces[f].rms;
      rf.max_error = seg.faces[f].max_error;
      rf.kind_rule = seg.faces[f].kind_rule;
    }
    rf.area = r.faces[f].area;
    rf.inferred = r.faces[f].inferred;
    rep.faces.push_back(rf);
  }
  for (const Relation& rel : r.relations) {
    double change = 0;
    for (int i : {rel.a, rel.b})
      change = std::max(change, r.faces[i].rms_after - r.faces[i].rms_before);
    rep.relations.push_back({relation_name(rel.kind), rel.a, rel.b, change});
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

retrieve::Query scan_query(const PointCloud& cloud, const ProgressFn& progress) {
  ConvertOptions opt;
  opt.solid = false;
  const ConvertResult r = convert_scan(cloud, opt, progress);
  return retrieve::make_query(cloud.positions, r.normals, r.segmentation.labels, r.label_surfaces(),
                              r.stats.spacing, r.stats.noise, cloud.scanner_position());
}

}  // namespace c2c
