#include "c2c/pipeline/convert.h"

#include <algorithm>
#include <chrono>
#include <map>

#include "c2c/brep/patches.h"
#include "c2c/neigh/knn_index.h"
#include "c2c/neigh/neighborhoods.h"
#include "c2c/neigh/normals.h"

namespace c2c {

namespace {

class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// Face pairs that share graph edges, with at least a few of them (boundary points whose
// neighbours belong to the other face).
std::vector<std::pair<int, int>> face_adjacency(const Neighborhoods& graph, const std::vector<int>& labels) {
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

// Outward normals per point: the file's, or PCA normals oriented toward the scanner (organised
// grids) or by MST propagation with the overall sense pointing away from the centroid.
std::vector<Eigen::Vector3d> oriented_normals(const PointCloud& cloud, const Neighborhoods& graph,
                                              const KnnIndex& index, const ScanStats& stats,
                                              bool reestimate, const ProgressFn& progress) {
  if (cloud.has_normals() && !reestimate) return scan_normals(cloud, graph);
  const int kn = normal_neighbours(stats);
  std::vector<Eigen::Vector3d> n = kn <= 12 || cloud.size() <= std::size_t(kn)
                                       ? estimate_normals(cloud.positions, graph, nullptr, progress)
                                       : estimate_normals(cloud.positions, index, kn, progress);
  if (cloud.grid || cloud.sensor_origin) {
    orient_normals_toward(cloud.positions, cloud.sensor_origin.value_or(Eigen::Vector3d::Zero()), n);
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

}  // namespace

ConvertResult convert_scan(const PointCloud& cloud, const ConvertOptions& opt, const ProgressFn& progress) {
  ConvertResult r;
  Stopwatch clock;
  const KnnIndex index(cloud.positions);
  r.stats = compute_scan_stats(cloud.positions, index);
  const Neighborhoods graph = cloud.grid ? grid_graph(cloud)
                                         : knn_graph(cloud.positions, index, {.k = 12, .symmetric = true}, progress);
  r.timings.emplace_back("neighbourhoods", clock.lap());
  r.normals = oriented_normals(cloud, graph, index, r.stats, opt.reestimate_normals, progress);
  r.timings.emplace_back("normals", clock.lap());
  r.segmentation = segment_by_fitting(cloud, graph, r.normals, r.stats, opt.segment, progress);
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
  if (opt.snap) {
    r.snap = snap_relations(snap_in, so);
  } else {
    for (const SnapFace& f : snap_in) r.snap.surfaces.push_back(f.surface);
  }
  r.timings.emplace_back("snapping", clock.lap());

  r.face_area.assign(seg.faces.size(), 0);
  r.face_inferred.assign(seg.faces.size(), false);
  if (opt.solid && !known.empty()) {
    // Each point's normal, made consistent over its face: the face's majority sense along the
    // fitted surface's normal, applied to the exact surface normal (robust to local flips).
    std::vector<SolidFace> sf;
    for (std::size_t k = 0; k < known.size(); ++k) {
      const SegmentFace& face = seg.faces[known[k]];
      SolidFace s{r.snap.surfaces[k], pts[known[k]], {}};
      double sense = 0;
      for (std::size_t j = 0; j < face.points.size(); ++j)
        sense += surface_normal(s.surface, s.points[j]).dot(r.normals[face.points[j]]);
      for (const auto& p : s.points) s.normals.push_back((sense >= 0 ? 1 : -1) * surface_normal(s.surface, p));
      sf.push_back(std::move(s));
    }
    SolidOptions sopt;
    // Points per unit area for Poisson-like sampling at the measured median spacing.
    sopt.density = std::log(2.0) / (3.14159265358979 * r.stats.spacing * r.stats.spacing);
    r.solid = build_solid(sf, sopt);
    r.timings.emplace_back("solid", clock.lap());
  }
  if (!r.solid.shape.is_null() && r.solid.closed && r.solid.valid) {
    r.model = r.solid.shape;
    for (const SolidResultFace& f : r.solid.faces) {
      if (f.source < 0) continue;
      const int face = known[f.source];
      r.face_area[face] += f.area;
      r.face_inferred[face] = r.face_inferred[face] || f.inferred;
    }
    for (SolidEdge e : r.solid.edges) {
      e.face_a = e.face_a >= 0 ? known[e.face_a] : -1;
      e.face_b = e.face_b >= 0 ? known[e.face_b] : -1;
      r.edges.push_back(e);
    }
  } else {
    r.note = !r.solid.note.empty() ? r.solid.note
             : !opt.solid          ? "solid construction was not asked for"
                                   : "the solid built was not valid and closed";
    if (!r.solid.shape.is_null() && !r.solid.closed) r.note = "the inside cells' boundary is not closed";
    const PatchResult patches = build_patches(r.snap.surfaces, [&] {
      std::vector<std::vector<Eigen::Vector3d>> v;
      for (int f : known) v.push_back(pts[f]);
      return v;
    }());
    r.model = patches.shape;
    for (std::size_t k = 0; k < known.size(); ++k) {
      r.face_area[known[k]] = patches.areas[k];
      // Each patch is bounded by its points' outline: one approximate boundary per face.
      if (patches.areas[k] > 0) r.edges.push_back({known[k], -1, EdgeKind::kApproximate, 0});
    }
    r.timings.emplace_back("patches", clock.lap());
  }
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
  for (const Relation& rel : r.snap.relations) {
    double change = 0;
    for (int i : {rel.a, rel.b})
      if (i >= 0 && i < static_cast<int>(r.snap.rms_after.size()))
        change = std::max(change, r.snap.rms_after[i] - r.snap.rms_before[i]);
    rep.relations.push_back({relation_name(rel.kind), face_of_known[rel.a], face_of_known[rel.b], change});
  }
  for (const SolidEdge& e : r.edges) rep.edges.push_back({e.face_a, e.face_b, edge_kind_name(e.kind), e.length});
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
  return rep;
}

}  // namespace c2c
