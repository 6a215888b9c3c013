#include "c2c/pipeline/convert.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>

#include "c2c/brep/closure.h"
#include "c2c/brep/patches.h"
#include "c2c/core/deadline.h"
#include "c2c/core/stopwatch.h"
#include "c2c/neigh/free_space.h"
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

// Outward normals per point: the file's (unless `estimate`), or PCA normals (`pca`, when the kNN
// pass gave them) oriented toward the scanner, or outward through `free` when no scanner
// position is known (then the sense is a guess, see orient_faces_outward).
std::vector<Eigen::Vector3d> oriented_normals(const PointCloud& cloud, const Neighborhoods& graph,
                                              const KnnIndex& index, const ScanStats& stats,
                                              bool estimate, const FreeSpace* free,
                                              std::vector<Eigen::Vector3d> pca,
                                              const ProgressFn& progress) {
  if (!estimate) return scan_normals(cloud, graph);
  const int kn = normal_neighbours(stats);
  std::vector<Eigen::Vector3d> n = !pca.empty() ? std::move(pca)
                                   : kn <= 12 || cloud.size() <= std::size_t(kn)
                                       ? estimate_normals(cloud.positions, graph, nullptr, progress)
                                       : estimate_normals(cloud.positions, index, kn, progress);
  if (free)
    orient_normals_outward(cloud.positions, graph, *free, n, progress);
  else
    orient_normals_toward(cloud.positions, cloud.sensor_origin.value_or(Eigen::Vector3d::Zero()),
                          n);
  return n;
}

// Propagation keeps normals consistent within a smooth surface, not across every crease: a face
// whose rays (through `free`) tell its sense has its normals turned outward and fixed. A face the
// rays leave open (a table's sheet, free both above and below) was seen from its outer side, as
// every face a scanner sees is: when the decided faces' mean normal says clearly where the scan
// was seen from (one view, or views from one side), such a face is turned toward it and fixed
// too, if it faces that way or away clearly. The rest (points of no face; faces seen edge-on or
// from all around) take their sense from the fixed ones again.
void orient_faces_outward(const std::vector<Eigen::Vector3d>& points, const Neighborhoods& graph,
                          const Segmentation& seg, const FreeSpace& free,
                          std::vector<Eigen::Vector3d>& normals, const ProgressFn& progress) {
  constexpr std::size_t kMinPoints = 50, kSamples = 200;
  // The decided faces' mean normal must be at least this long to tell a view side, and an open
  // face's mean normal at least this much along it (or against it) to take that side.
  constexpr double kViewSide = 0.25, kFacing = 0.25;
  std::vector<char> fixed(points.size(), 0);
  std::vector<int> open;
  Eigen::Vector3d view = Eigen::Vector3d::Zero();
  std::size_t decided = 0;
  auto mean_normal = [&](const SegmentFace& face) {
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (PointId i : face.points) m += normals[i];
    return Eigen::Vector3d(m / double(face.points.size()));
  };
  auto fix = [&](const SegmentFace& face, bool flip) {
    for (PointId i : face.points) {
      if (flip) normals[i] = -normals[i];
      fixed[i] = 1;
    }
  };
  for (std::size_t f = 0; f < seg.faces.size(); ++f) {
    const SegmentFace& face = seg.faces[f];
    if (face.points.size() < kMinPoints) continue;
    const int sense = free.sense(points, normals, face.points, kFaceSenseShare, kSamples);
    if (sense == 0) {
      open.push_back(static_cast<int>(f));
      continue;
    }
    fix(face, sense < 0);
    view += mean_normal(face) * double(face.points.size());
    decided += face.points.size();
  }
  if (decided == 0) return;
  view /= double(decided);
  if (view.norm() >= kViewSide)
    for (int f : open) {
      const double along = mean_normal(seg.faces[f]).dot(view.normalized());
      if (std::abs(along) >= kFacing) fix(seg.faces[f], along < 0);
    }
  orient_normals_mst(points, graph, normals, progress, &fixed);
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
  auto restore_ids = [&order](std::vector<PointId>& ids) {
    for (PointId& i : ids) i = order[i];
    std::sort(ids.begin(), ids.end());
  };
  for (SegmentFace& f : r.segmentation.faces) restore_ids(f.points);
  if (r.scene) {
    restore(r.scene->object_of);
    for (SceneObject& o : r.scene->objects) restore_ids(o.points);
  }
  for (ConvertObject& o : r.objects) restore_ids(o.points);
}

// The faces with a surface (segmentation ids in `known`) snapped to exact relations (`snap` false
// keeps the fits as they are), into r's faces and relations; but the snapped surface of `keep`
// (one of `known`, or -1) is returned instead of stored.
std::optional<Surface> snap_faces(ConvertResult& r, const std::vector<int>& known,
                                  const std::vector<std::vector<Eigen::Vector3d>>& pts,
                                  const std::vector<std::pair<int, int>>& adjacency, bool snap,
                                  double time_limit_s, int keep = -1) {
  const Segmentation& seg = r.segmentation;
  // B-spline faces keep their fits: no relation involves them.
  std::vector<int> analytic;
  for (int f : known)
    if (kind_of(*seg.faces[f].surface) != SurfaceKind::kBSpline) analytic.push_back(f);
  std::vector<SnapFace> in;
  for (int f : analytic) in.push_back({*seg.faces[f].surface, pts[f]});
  std::vector<int> local(seg.faces.size(), -1);
  for (std::size_t k = 0; k < analytic.size(); ++k) local[analytic[k]] = static_cast<int>(k);
  SnapOptions so;
  so.noise = std::max(seg.noise, 1e-6 * r.stats.bbox.diagonal());
  for (auto [a, b] : adjacency)
    if (local[a] >= 0 && local[b] >= 0) so.adjacent.emplace_back(local[a], local[b]);
  so.time_limit_s = time_limit_s;
  SnapResult s;
  if (snap) s = snap_relations(in, so);
  std::optional<Surface> kept;
  for (int f : known) {
    const int k = local[f];
    const bool snapped = snap && k >= 0;
    const Surface& surface = snapped ? s.surfaces[k] : *seg.faces[f].surface;
    if (f == keep) {
      kept = surface;
      continue;
    }
    ConvertFace& face = r.faces[f];
    face.surface = surface;
    face.rms_before = snapped ? s.rms_before[k] : seg.faces[f].rms;
    face.rms_after = snapped ? s.rms_after[k] : seg.faces[f].rms;
  }
  auto append = [&analytic](std::vector<Relation>& to, const std::vector<Relation>& v) {
    for (Relation x : v) to.push_back({x.kind, analytic[x.a], analytic[x.b]});
  };
  append(r.relations, s.relations);
  append(r.dropped, s.dropped);
  return kept;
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

// The closure's solid as a part of the model: its faces and edges in face ids (the closing planes
// it uses become faces after the others), with the ids of its faces no point supports.
Shape solid_part(ConvertResult& r, const std::vector<int>& known, const std::vector<Plane>& closing,
                 SolidResult& solid, std::vector<int>& inferred) {
  std::vector<int> id(known.begin(), known.end());  // face id of each solid source
  for (std::size_t c = 0; c < closing.size(); ++c) {
    double area = 0;
    for (const SolidResultFace& f : solid.faces)
      if (f.source == static_cast<int>(known.size() + c)) area += f.area;
    id.push_back(area > 0 ? static_cast<int>(r.faces.size()) : -1);
    if (area > 0) r.faces.push_back({closing[c], 0, 0, 0, true});
  }
  auto face_id = [&id](int source) {
    return source >= 0 && source < static_cast<int>(id.size()) ? id[source] : -1;
  };
  for (SolidResultFace& f : solid.faces) {
    f.source = face_id(f.source);
    r.model_face_ids.push_back(f.source);
    if (f.source < 0) continue;
    r.faces[f.source].area += f.area;
    r.faces[f.source].inferred = r.faces[f.source].inferred || f.inferred;
  }
  for (int f : id)
    if (f >= 0 && r.faces[f].inferred) inferred.push_back(f);
  for (SolidEdge e : solid.edges)
    r.edges.push_back({face_id(e.face_a), face_id(e.face_b), e.kind, e.length});
  solid.edges.clear();
  return solid.shape;
}

// Where no solid is kept: each face with a surface trimmed to its points' outline, one
// approximate boundary each, as a part of the model.
Shape patches_part(ConvertResult& r, const std::vector<int>& known,
                   const std::vector<std::vector<Eigen::Vector3d>>& pts) {
  std::vector<Surface> surfaces;
  std::vector<std::vector<Eigen::Vector3d>> points;
  for (int f : known) {
    surfaces.push_back(*r.faces[f].surface);
    points.push_back(pts[f]);
  }
  const PatchResult patches = build_patches(surfaces, points);
  for (std::size_t k = 0; k < known.size(); ++k) {
    r.faces[known[k]].area = patches.areas[k];
    if (!(patches.areas[k] > 0)) continue;
    r.model_face_ids.push_back(known[k]);
    r.edges.push_back({known[k], -1, EdgeKind::kApproximate, 0});
  }
  return patches.shape;
}

// Share of `ids`' points on faces with a surface (unknown regions explain nothing).
double explained_share(const Segmentation& seg, const std::vector<PointId>& ids) {
  std::size_t on = 0;
  for (PointId i : ids) on += seg.labels[i] >= 0 && seg.faces[seg.labels[i]].surface;
  return static_cast<double>(on) / static_cast<double>(std::max<std::size_t>(1, ids.size()));
}

// A scan (an object) that engineering surfaces mostly do not explain (foliage, a random walk) is
// no part: at least this share of its points must lie on faces with a surface.
constexpr double kPart = 0.5;

std::string unexplained_note(double explained) {
  return "only " + std::to_string(std::lround(100 * explained)) +
         "% of the points lie on engineering surfaces: no solid is attempted";
}

// The stages after segmentation (snapping, the solid, the model), on one part or on each object
// of a scene, and what they share: the faces' points and adjacency, and the time left.
class Stages {
 public:
  Stages(ConvertResult& r, const PointCloud& cloud, const Neighborhoods& graph,
         const ConvertOptions& opt, Deadline deadline)
      : cloud_(cloud),
        opt_(opt),
        seg_(r.segmentation),
        deadline_(deadline),
        spacing_(r.stats.spacing),
        noise_(r.stats.noise) {
    pts_.resize(seg_.faces.size());
    for (std::size_t f = 0; f < seg_.faces.size(); ++f)
      for (PointId i : seg_.faces[f].points) pts_[f].push_back(cloud.positions[i]);
    adjacency_ = face_adjacency(graph, seg_.labels);
    r.faces.assign(seg_.faces.size(), {});
  }

  // The whole scan as one part.
  void convert_part(ConvertResult& r, Stopwatch& clock) const {
    std::vector<int> all(seg_.faces.size());
    std::iota(all.begin(), all.end(), 0);
    const std::vector<int> known = with_surface(all);
    std::vector<PointId> ids(cloud_.size());
    std::iota(ids.begin(), ids.end(), 0);
    const double explained = explained_share(seg_, ids);
    const bool part = explained >= kPart;
    snap_faces(r, known, pts_, adjacency_, opt_.snap && part,
               remaining(SnapOptions{}.time_limit_s));
    r.timings.emplace_back("snapping", clock.lap());
    std::vector<Plane> closing;
    bool closed = false;
    if (opt_.solid && !known.empty() && !part) r.solid.note = unexplained_note(explained);
    if (opt_.solid && !known.empty() && part) {
      const ClosureOptions co = closure_options(remaining(opt_.closure.solid.time_limit_s));
      Closure c = close_solid(solid_faces(r, known, pts_), cloud_.positions, co);
      closed = c.outcome == ClosureOutcome::kClosed;
      r.solid = std::move(c.solid);
      closing = std::move(c.closing);
      r.timings.emplace_back("solid", clock.lap());
    }
    if (closed) {
      std::vector<int> inferred;
      r.model = solid_part(r, known, closing, r.solid, inferred);
    } else {
      r.note = !r.solid.note.empty() ? r.solid.note
               : !opt_.solid         ? "solid construction was not asked for"
                                     : "the solid built was not valid and closed";
      r.model = patches_part(r, known, pts_);
      r.timings.emplace_back("patches", clock.lap());
    }
  }

  // Each object of the scene on its own, the support's plane its bottom; the objects share the
  // stages' time in turn, each by its share of the faces still to convert (what the snapping and
  // the arrangement cost grows with: an even share gave each of learn33's six objects about 2 of
  // the 12 s at its turn, and under load one of them no longer closed). The model holds one part
  // per object, then the support when kept.
  void convert_objects(ConvertResult& r, Stopwatch& clock) const {
    const Scene& scene = *r.scene;
    r.faces[scene.support].surface = seg_.faces[scene.support].surface;
    r.faces[scene.support].rms_before = r.faces[scene.support].rms_after =
        seg_.faces[scene.support].rms;
    const Deadline snap_time = Deadline::limit(remaining(SnapOptions{}.time_limit_s));
    const Deadline solid_time = Deadline::limit(remaining(opt_.closure.solid.time_limit_s));
    double snapping = 0, solid = 0;
    std::vector<Shape> parts;
    std::vector<std::string> open;
    auto weight = [&](std::size_t o) {
      return std::max<std::size_t>(1, scene.objects[o].faces.size());
    };
    std::size_t left = 0;  // the weights of the objects still to convert
    for (std::size_t o = 0; o < scene.objects.size(); ++o) left += weight(o);
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
      const double share = double(weight(o)) / double(left);
      left -= weight(o);
      Stopwatch watch;
      r.objects.push_back(convert_object(r, scene.objects[o], snap_time.option_left(0.1) * share,
                                         solid_time.option_left(0.1) * share, watch, snapping,
                                         solid));
      if (!r.objects.back().closed)
        open.push_back("object " + std::to_string(o) + ": " + r.objects.back().note);
    }
    for (const ConvertObject& o : r.objects) parts.push_back(o.model);
    if (opt_.keep_support) parts.push_back(patches_part(r, {scene.support}, pts_));
    r.timings.emplace_back("snapping", snapping);
    r.timings.emplace_back("solid", solid);
    r.model = compound_of(parts);
    r.solid.closed = open.empty();
    r.solid.valid = r.model.summary().valid;
    r.solid.mass = mass_properties(r.model);
    if (!open.empty()) {
      r.note = std::to_string(open.size()) + " of " + std::to_string(scene.objects.size()) +
               " objects are not closed solids";
      for (const std::string& why : open) r.note += "; " + why;
    }
    clock.lap();
  }

 private:
  // One object: its faces snapped with the support's (whose snapped copy places only this
  // object's bottom: the support keeps the scene's fit), then closed on the support; its model
  // part is its model, and the seconds each stage took join `snapping` and `solid`.
  ConvertObject convert_object(ConvertResult& r, const SceneObject& object, double snap_s,
                               double solid_s, Stopwatch& watch, double& snapping,
                               double& solid) const {
    const Scene& scene = *r.scene;
    ConvertObject out;
    out.faces = object.faces;
    out.points = object.points;
    std::vector<Eigen::Vector3d> at;
    for (PointId i : object.points) at.push_back(cloud_.positions[i]);
    out.bbox = bounding_box(at);
    const std::vector<int> known = with_surface(object.faces);
    const double explained = explained_share(seg_, object.points);
    const bool part = explained >= kPart && !known.empty();
    std::vector<int> with_support = known;
    with_support.push_back(scene.support);
    Plane bottom = std::get<Plane>(
        *snap_faces(r, with_support, pts_, adjacency_, opt_.snap && part, snap_s, scene.support));
    if (bottom.normal.dot(scene.plane.normal) > 0) bottom.normal = -bottom.normal;
    snapping += watch.lap();
    Closure c;
    if (!opt_.solid) {
      c.solid.note = "solid construction was not asked for";
    } else if (!part) {
      c.solid.note =
          known.empty() ? "no face of it has an engineering surface" : unexplained_note(explained);
    } else {
      ClosureOptions co = closure_options(solid_s);
      co.support = bottom;
      c = close_solid(solid_faces(r, known, pts_), at, co);
    }
    out.dropped_bodies = c.solid.dropped_bodies;
    if (c.outcome == ClosureOutcome::kClosed) {
      out.closed = true;
      out.valid = c.solid.valid;
      out.mass = c.solid.mass;
      const std::size_t first = r.faces.size();
      out.model = solid_part(r, known, c.closing, c.solid, out.inferred_faces);
      for (std::size_t f = first; f < r.faces.size(); ++f) out.faces.push_back(int(f));
    } else {
      out.note = !c.solid.note.empty() ? c.solid.note : "the solid built was not valid and closed";
      out.model = patches_part(r, known, pts_);
      for (int f : known) out.mass.area += r.faces[f].area;
    }
    solid += watch.lap();
    return out;
  }

  std::vector<int> with_surface(const std::vector<int>& faces) const {
    std::vector<int> out;
    for (int f : faces)
      if (seg_.faces[f].surface) out.push_back(f);
    return out;
  }
  double remaining(double fallback) const {
    return deadline_.limited() ? deadline_.option_left(0.1) : fallback;
  }
  // The closure's options at the scan's density, with `time_limit_s` for every attempt.
  ClosureOptions closure_options(double time_limit_s) const {
    ClosureOptions co = opt_.closure;
    co.solid.time_limit_s = time_limit_s;
    // Points per unit area for Poisson-like sampling at the measured median spacing.
    co.solid.density = std::log(2.0) / (std::numbers::pi * spacing_ * spacing_);
    co.one_view = static_cast<bool>(cloud_.grid);
    co.noise = noise_;
    return co;
  }

  const PointCloud& cloud_;
  const ConvertOptions& opt_;
  const Segmentation& seg_;
  Deadline deadline_;
  double spacing_;
  double noise_;  // the scan's random error (the local estimate: what carries points past edges)
  std::vector<std::vector<Eigen::Vector3d>> pts_;
  std::vector<std::pair<int, int>> adjacency_;
};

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
  const bool pca_normals = !cloud.has_normals() || opt.reestimate_normals;
  // Without a scanner position the normals' sense comes from the scan's free space.
  std::optional<FreeSpace> free;
  if (pca_normals && !cloud.grid && !cloud.sensor_origin)
    free.emplace(cloud.positions, 2 * r.stats.spacing);
  r.normals = oriented_normals(cloud, graph, index, r.stats, pca_normals, free ? &*free : nullptr,
                               std::move(pca), progress);
  r.timings.emplace_back("normals", clock.lap());
  SegmentOptions segment = opt.segment;
  if (pca_normals && !segment.normal_neighbours && kn > 12 && cloud.size() > std::size_t(kn))
    segment.normal_neighbours = kn;  // as oriented_normals estimated them
  r.segmentation = segment_by_fitting(cloud, graph, r.normals, r.stats, segment, progress);
  if (free) {
    orient_faces_outward(cloud.positions, graph, r.segmentation, *free, r.normals, progress);
    free.reset();
  }
  r.timings.emplace_back("segmentation", clock.lap());
  if (opt.scene) {
    SceneOptions scene;
    scene.min_face_points = opt.segment.min_face_points;
    r.scene = find_scene(cloud.positions, r.normals, graph, r.segmentation, r.stats, scene);
    r.timings.emplace_back("scene", clock.lap());
  }
  // Stages after segmentation share what is left of the time limit (else their own defaults).
  double spent = 0;
  for (const auto& [stage, s] : r.timings) spent += s;
  const Stages stages(r, cloud, graph, opt,
                      opt.segment.time_limit_s > 0
                          ? Deadline::after(opt.segment.time_limit_s - spent)
                          : Deadline());
  if (r.scene)
    stages.convert_objects(r, clock);
  else
    stages.convert_part(r, clock);
  restore_order(r, order);
  return r;
}

report::ConversionReport conversion_report(const ConvertResult& r) {
  report::ConversionReport rep;
  rep.points = r.segmentation.labels.size();
  rep.spacing = r.stats.spacing;
  rep.noise = r.segmentation.noise;
  rep.noise_rule = r.segmentation.noise_rule;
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
  const ShapeSummary built = r.model.summary();
  rep.solid.valid = built.valid;
  rep.solid.solids = built.solids;
  rep.solid.volume = rep.solid.closed ? m.volume : 0;
  rep.solid.area = m.area;
  rep.solid.centroid = m.centroid;
  rep.solid.principal_moments = m.principal_moments;
  rep.solid.repair = r.solid.repair;
  rep.solid.note = r.note;
  rep.solid.dropped_bodies = r.solid.dropped_bodies;
  rep.timings = r.timings;
  rep.model_faces = r.model_face_ids;
  if (r.scene) rep.support = report::SupportReport{r.scene->support, r.scene->plane};
  for (const ConvertObject& o : r.objects)
    rep.objects.push_back({o.faces, o.points.size(), o.bbox.min, o.bbox.max, o.closed, o.valid,
                           o.closed ? o.mass.volume : 0, o.mass.area, o.inferred_faces, o.note,
                           o.dropped_bodies});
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
