#include "c2c/brep/solid.h"

#include <BOPAlgo_MakerVolume.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepTools.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Eigen/Geometry>
#include <GProp_GProps.hxx>
#include <GProp_PrincipalProps.hxx>
#include <Geom2d_Curve.hxx>
#include <Message_ProgressIndicator.hxx>
#include <Message_ProgressScope.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>

#include "c2c/brep/occt_shape.h"
#include "c2c/core/error.h"
#include "guarded_occt.h"
#include "min_cut.h"
#include "occt_geometry.h"

namespace c2c {

std::string edge_kind_name(EdgeKind k) {
  switch (k) {
    case EdgeKind::kExact:
      return "exact";
    case EdgeKind::kTangent:
      return "tangent";
    case EdgeKind::kApproximate:
      return "approximate";
  }
  return "exact";
}

namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kTwoPi = 2 * std::numbers::pi;

// The surface of f over its points' parameter range plus the margin (full turns for periodic
// directions, whole spheres and tori): large enough to meet its neighbours across a gap.
TopoDS_Face extended_face(const SolidFace& f, const Handle(Geom_Surface) & g, double margin,
                          const std::vector<Vec3>& corners, bool span_box) {
  double u0 = 0, u1 = kTwoPi, v0 = 0, v1 = kTwoPi;
  const SurfaceKind kind = kind_of(f.surface);
  // A face spans its points plus the margin; with span_box (or without points) also the scan's
  // bounding box, where an unseen neighbour may meet it.
  std::vector<Vec3> extent;
  if (span_box || f.points.empty()) extent = corners;
  extent.insert(extent.end(), f.points.begin(), f.points.end());
  if (kind == SurfaceKind::kSphere) {
    v0 = -std::numbers::pi / 2;
    v1 = std::numbers::pi / 2;
  } else if (kind != SurfaceKind::kTorus) {
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (const Vec3& p : extent) {
      double uv[2];
      occt::surface_uv(g, p, uv[0], uv[1]);
      for (int k = 0; k < 2; ++k) {
        lo[k] = std::min(lo[k], uv[k]);
        hi[k] = std::max(hi[k], uv[k]);
      }
    }
    v0 = lo[1] - margin;
    v1 = hi[1] + margin;
    if (kind == SurfaceKind::kPlane) {
      u0 = lo[0] - margin;
      u1 = hi[0] + margin;
    }
    if (kind == SurfaceKind::kCone) v0 = std::max(v0, 0.0);
  }
  BRepBuilderAPI_MakeFace mf(g, u0, u1, v0, v1, 1e-7);
  return mf.IsDone() ? mf.Face() : TopoDS_Face();
}

Vec3 surface_normal_at(const Handle(Geom_Surface) & g, double u, double v) {
  gp_Pnt p;
  gp_Vec du, dv;
  g->D1(u, v, p, du, dv);
  const gp_Vec n = du.Crossed(dv);
  const double len = n.Magnitude();
  if (len <= 0) return Vec3::Zero();
  return Vec3(n.X(), n.Y(), n.Z()) / len;
}

// Unit normal of face (as oriented) at the middle of one of its edges.
Vec3 normal_at_edge(const TopoDS_Edge& e, const TopoDS_Face& face) {
  double f, l;
  const Handle(Geom2d_Curve) c = BRep_Tool::CurveOnSurface(e, face, f, l);
  if (c.IsNull()) return Vec3::Zero();
  const gp_Pnt2d uv = c->Value(0.5 * (f + l));
  const BRepAdaptor_Surface s(face);
  gp_Pnt p;
  gp_Vec du, dv;
  s.D1(uv.X(), uv.Y(), p, du, dv);
  gp_Vec n = du.Crossed(dv);
  if (n.Magnitude() < 1e-300) return Vec3::Zero();
  n.Normalize();
  if (face.Orientation() == TopAbs_REVERSED) n.Reverse();
  return {n.X(), n.Y(), n.Z()};
}

// Lets the boolean give up past a time limit (0: none).
class Deadline : public Message_ProgressIndicator {
 public:
  explicit Deadline(double seconds)
      : end_(std::chrono::steady_clock::now() +
             std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                 std::chrono::duration<double>(seconds))),
        limited_(seconds > 0) {}
  Standard_Boolean UserBreak() override {
    return limited_ && std::chrono::steady_clock::now() > end_;
  }
  void Show(const Message_ProgressScope&, const Standard_Boolean) override {}

 private:
  std::chrono::steady_clock::time_point end_;
  bool limited_;
};

// The input surface a face lies on, found by geometry (ShapeFix may rebuild a face on a copy
// of its surface): the one nearest a point inside the face, within tol; -1 if none.
int nearest_surface(const TopoDS_Face& face, const std::vector<SolidFace>& faces, double tol) {
  double u0, u1, v0, v1;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  const BRepAdaptor_Surface s(face);
  BRepTopAdaptor_FClass2d cls(face, 1e-9);
  // The middle of the parameter box may fall outside the face: try a few points on a grid.
  for (int k = 0; k < 25; ++k) {
    const gp_Pnt2d uv(u0 + (u1 - u0) * (0.1 + 0.2 * (k % 5)),
                      v0 + (v1 - v0) * (0.1 + 0.2 * (k / 5)));
    if (cls.Perform(uv, Standard_False) != TopAbs_IN) continue;
    const gp_Pnt p = s.Value(uv.X(), uv.Y());
    int best = -1;
    double d = tol;
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const double di = std::abs(signed_distance(faces[i].surface, Vec3(p.X(), p.Y(), p.Z())));
      if (di <= d) {
        d = di;
        best = static_cast<int>(i);
      }
    }
    return best;
  }
  return -1;
}

struct Occurrence {
  int cell;
  TopoDS_Face face;  // oriented as in the cell's shell: its normal points out of the cell
};

struct PieceEvidence {
  double points = 0;    // points found on the piece (scaled back from the subsample)
  double agree = 0;     // of them: normal along the surface normal minus against it
  double expected = 0;  // points its area would hold
  double area = 0;
};

}  // namespace

MassProperties mass_properties(const Shape& shape) {
  MassProperties m;
  if (shape.is_null()) return m;
  const TopoDS_Shape& s = shape.impl().shape;
  GProp_GProps area;
  BRepGProp::SurfaceProperties(s, area);
  m.area = area.Mass();
  if (TopExp_Explorer(s, TopAbs_SOLID).More()) {
    GProp_GProps vol;
    BRepGProp::VolumeProperties(s, vol);
    m.volume = vol.Mass();
    const gp_Pnt c = vol.CentreOfMass();
    m.centroid = {c.X(), c.Y(), c.Z()};
    const GProp_PrincipalProps pp = vol.PrincipalProperties();
    double i1, i2, i3;
    pp.Moments(i1, i2, i3);
    m.principal_moments = {i1, i2, i3};
    int col = 0;
    for (const gp_Vec& a :
         {pp.FirstAxisOfInertia(), pp.SecondAxisOfInertia(), pp.ThirdAxisOfInertia()})
      m.principal_axes.col(col++) = Eigen::Vector3d(a.X(), a.Y(), a.Z()).normalized();
  }
  return m;
}

namespace {

// One construction; fuzzy > 0 lets the boolean treat entities that close as coincident.
SolidResult build_solid_once(const std::vector<SolidFace>& faces, const SolidOptions& opt,
                             double fuzzy) {
  silence_occt_messages();
  if (!(opt.density > 0))
    throw Error(ErrorCode::kInternal, "build_solid: density must be positive");
  SolidResult out;
  if (faces.empty()) {
    out.note = "no faces";
    return out;
  }
  Eigen::AlignedBox3d box;
  for (const SolidFace& f : faces)
    for (const Vec3& p : f.points) box.extend(p);
  std::vector<Vec3> corners;
  for (int c = 0; c < 8; ++c)
    corners.push_back(box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  const double margin = opt.margin > 0 ? opt.margin : 0.15 * box.diagonal().norm();
  try {
    // 1. Extended surfaces and their arrangement.
    std::vector<Handle(Geom_Surface)> geoms;
    std::map<const Geom_Surface*, int> origin_of_surface;
    TopTools_ListOfShape args;
    for (std::size_t i = 0; i < faces.size(); ++i) {
      geoms.push_back(occt::geom_surface(faces[i].surface));
      origin_of_surface[geoms.back().get()] = static_cast<int>(i);
      const TopoDS_Face f = extended_face(faces[i], geoms.back(), margin, corners, opt.span_box);
      if (!f.IsNull()) args.Append(f);
    }
    BOPAlgo_MakerVolume mv;
    mv.SetArguments(args);
    mv.SetRunParallel(true);
    mv.SetIntersect(true);
    mv.SetAvoidInternalShapes(true);  // dangling pieces inside a cell bound nothing
    if (fuzzy > 0) mv.SetFuzzyValue(fuzzy);
    const Handle(Deadline) deadline = new Deadline(opt.time_limit_s);
    mv.Perform(deadline->Start());
    if (mv.HasErrors()) {
      out.note = deadline->UserBreak() ? "the boolean arrangement ran out of time"
                                       : "the boolean arrangement of the extended surfaces failed";
      return out;
    }
    // 2. Cells and their faces ("pieces"), each piece on one input surface.
    TopTools_IndexedMapOfShape pieces;
    std::vector<std::vector<Occurrence>> occ;
    std::vector<int> origin;
    int cells = 0;
    for (TopExp_Explorer c(mv.Shape(), TopAbs_SOLID); c.More(); c.Next(), ++cells)
      for (TopExp_Explorer e(c.Current(), TopAbs_FACE); e.More(); e.Next()) {
        const TopoDS_Face f = TopoDS::Face(e.Current());
        if (f.Orientation() != TopAbs_FORWARD && f.Orientation() != TopAbs_REVERSED) continue;
        const int idx = pieces.Add(f) - 1;
        if (idx == static_cast<int>(occ.size())) {
          occ.emplace_back();
          TopLoc_Location loc;
          const auto it = origin_of_surface.find(BRep_Tool::Surface(f, loc).get());
          origin.push_back(it == origin_of_surface.end() ? -1 : it->second);
        }
        occ[idx].push_back({cells, f});
      }
    out.cells = cells;
    if (cells == 0) {
      out.note = "the surfaces enclose no volume (the scan does not surround the part)";
      return out;
    }
    // 3. Point evidence on every piece.
    std::vector<std::vector<int>> pieces_of(faces.size());
    for (std::size_t s = 0; s < origin.size(); ++s)
      if (origin[s] >= 0) pieces_of[origin[s]].push_back(static_cast<int>(s));
    std::vector<PieceEvidence> ev(origin.size());
    for (std::size_t s = 0; s < origin.size(); ++s) {
      GProp_GProps g;
      BRepGProp::SurfaceProperties(pieces(static_cast<int>(s) + 1), g);
      ev[s].area = g.Mass();
      ev[s].expected = ev[s].area * opt.density;
    }
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const auto& pts = faces[i].points;
      if (pts.empty() || pieces_of[i].empty()) continue;
      std::vector<BRepTopAdaptor_FClass2d> cls;
      cls.reserve(pieces_of[i].size());
      for (int s : pieces_of[i]) cls.emplace_back(TopoDS::Face(pieces(s + 1)), 1e-9);
      const std::size_t stride = std::max<std::size_t>(1, pts.size() / opt.max_points_per_face);
      const double scale = static_cast<double>(stride);
      std::size_t last = 0;
      for (std::size_t k = 0; k < pts.size(); k += stride) {
        double u, v;
        occt::surface_uv(geoms[i], pts[k], u, v);
        const gp_Pnt2d uv(u, v);
        // Points of one face cluster: try the piece that took the previous point first.
        for (std::size_t t = 0; t < cls.size(); ++t) {
          const std::size_t j = (last + t) % cls.size();
          const TopAbs_State st = cls[j].Perform(uv, Standard_False);
          if (st != TopAbs_IN && st != TopAbs_ON) continue;
          PieceEvidence& e = ev[pieces_of[i][j]];
          e.points += scale;
          const double d = surface_normal_at(geoms[i], u, v).dot(faces[i].normals[k]);
          e.agree += d > 0 ? scale : (d < 0 ? -scale : 0);
          last = j;
          break;
        }
      }
    }
    // 4. Inside/outside by a minimum cut: source = inside, sink = outside (and the exterior).
    // sense[i] = -1 reads face i's normals reversed.
    const int S = cells, T = cells + 1;
    auto label = [&](const std::vector<int>& sense, std::vector<bool>* inside) {
      detail::MinCut cut(cells + 2);
      for (std::size_t s = 0; s < occ.size(); ++s) {
        const PieceEvidence& e = ev[s];
        const double agree = origin[s] >= 0 ? sense[origin[s]] * e.agree : 0;
        const double missing = std::max(0.0, e.expected - e.points);
        for (const Occurrence& o : occ[s]) {
          const double w = o.face.Orientation() == TopAbs_REVERSED ? -agree : agree;
          if (w > 0) cut.add(S, o.cell, w, true);
          if (w < 0) cut.add(o.cell, T, -w, true);
        }
        if (occ[s].size() == 2) cut.add(occ[s][0].cell, occ[s][1].cell, missing);
        if (occ[s].size() == 1) cut.add(occ[s][0].cell, T, missing, true);
      }
      const std::vector<bool> side = cut.source_side(S, T);
      if (inside) *inside = side;
      // Everything outside satisfies reversed evidence as well as inside-out: no alternative.
      const bool any = std::find(side.begin(), side.begin() + cells, true) != side.begin() + cells;
      return any ? cut.flow() : std::numeric_limits<double>::infinity();
    };
    // Normals oriented by propagation can come out reversed on a whole face (across a sharp
    // edge, or on the bore of a thin-walled pipe): flip the one face whose flip makes the
    // evidence most consistent with some labelling, while that helps. The steepest step, not
    // the first that helps: flipping the pipe's outer wall first also helps, and then no single
    // flip leads to the labelling that explains every face. One face at a time: all faces
    // flipped together read the evidence inside out, which a partial scan's unsupported
    // boundary can make look cheaper, and the orientation's overall sense is trusted.
    std::vector<int> sense(faces.size(), 1);
    double energy = label(sense, nullptr);
    for (std::size_t step = 0; step < faces.size(); ++step) {
      int best = -1;
      double best_energy = 0.98 * energy;
      for (std::size_t f = 0; f < faces.size(); ++f) {
        if (faces[f].points.empty()) continue;
        sense[f] = -sense[f];
        const double e = label(sense, nullptr);
        sense[f] = -sense[f];
        if (e < best_energy) {
          best_energy = e;
          best = static_cast<int>(f);
        }
      }
      if (best < 0) break;
      sense[best] = -sense[best];
      energy = best_energy;
    }
    for (int x : sense) out.flipped_faces += x < 0;
    std::vector<bool> inside;
    label(sense, &inside);
    // 5. The boundary of the inside cells, one shell per connected component.
    std::vector<TopoDS_Face> boundary;
    std::vector<int> boundary_piece;
    for (std::size_t s = 0; s < occ.size(); ++s) {
      int in = -1, n_in = 0;
      for (std::size_t k = 0; k < occ[s].size(); ++k)
        if (inside[occ[s][k].cell]) {
          ++n_in;
          in = static_cast<int>(k);
        }
      if (n_in != 1) continue;
      boundary.push_back(occ[s][in].face);
      boundary_piece.push_back(static_cast<int>(s));
    }
    for (int c = 0; c < cells; ++c) out.inside_cells += inside[c];
    double seen = 0, on_boundary = 0;
    for (const SolidFace& f : faces) seen += static_cast<double>(f.points.size());
    for (int s : boundary_piece) on_boundary += ev[s].points;
    out.explained = seen > 0 ? std::min(1.0, on_boundary / seen) : 0;
    if (boundary.empty()) {
      out.note = "no cell of the arrangement is supported as inside by the oriented points";
      return out;
    }
    BRep_Builder b;
    TopoDS_Compound all;
    b.MakeCompound(all);
    for (const auto& f : boundary) b.Add(all, f);
    TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
    TopExp::MapShapesAndAncestors(all, TopAbs_EDGE, TopAbs_FACE, edge_faces);
    TopTools_IndexedMapOfShape face_index;
    for (const auto& f : boundary) face_index.Add(f);
    std::vector<int> parent(boundary.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&parent](int x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (int e = 1; e <= edge_faces.Extent(); ++e) {
      int first = -1;
      for (const TopoDS_Shape& f : edge_faces(e)) {
        const int k = face_index.FindIndex(f) - 1;
        if (first < 0)
          first = k;
        else
          parent[find(k)] = find(first);
      }
    }
    std::map<int, TopoDS_Shell> shells;
    for (std::size_t k = 0; k < boundary.size(); ++k) {
      auto [it, fresh] = shells.try_emplace(find(static_cast<int>(k)));
      if (fresh) b.MakeShell(it->second);
      b.Add(it->second, boundary[k]);
    }
    TopoDS_Compound solids;
    b.MakeCompound(solids);
    int n_solids = 0;
    bool closed = true;
    TopoDS_Shape single;
    for (auto& [root, shell] : shells) {
      shell.Closed(BRep_Tool::IsClosed(shell));
      closed = closed && shell.Closed();
      TopoDS_Solid solid;
      b.MakeSolid(solid);
      b.Add(solid, shell);
      b.Add(solids, solid);
      single = solid;
      ++n_solids;
    }
    const TopoDS_Shape raw = n_solids == 1 ? single : TopoDS_Shape(solids);
    // 6. Merge pieces of one surface; map the result's faces back to inputs and evidence.
    // ShapeUpgrade_UnifySameDomain (OCCT 7.6) can run for minutes on a few hundred pieces of
    // spheres and tori, and on some arrangements of far fewer: beyond kMaxUnify pieces the solid
    // keeps them, and the unify runs under a time limit; either way the report says so.
    constexpr std::size_t kMaxUnify = 150;
    TopoDS_Shape result = raw;
    std::vector<std::pair<TopoDS_Shape, int>> piece_images;  // result face, boundary index
    bool unified = false;
    if (boundary.size() > kMaxUnify) {
      out.repair =
          "faces of one surface left unmerged (" + std::to_string(boundary.size()) + " pieces)";
    } else if (!(opt.unify_time_limit_s > 0)) {
      out.repair =
          "faces of one surface left unmerged (UnifySameDomain had already failed on these "
          "surfaces)";
    } else {
      std::string why;
      if (auto u = occt::unify_same_domain(raw, {boundary.begin(), boundary.end()},
                                           opt.unify_time_limit_s, why)) {
        result = u->shape;
        piece_images = std::move(u->images);
        unified = true;
      } else {
        out.repair = "faces of one surface left unmerged (" + why + ")";
        out.unify_failed = true;
      }
    }
    if (!unified)
      for (std::size_t k = 0; k < boundary.size(); ++k)
        piece_images.emplace_back(boundary[k], static_cast<int>(k));
    BRepCheck_Analyzer check(result);
    out.valid = check.IsValid();
    if (!out.valid) {
      // The faces ShapeFix rebuilt keep their pieces' evidence: follow its history.
      std::vector<TopoDS_Shape> images;
      for (const auto& [img, k] : piece_images) images.push_back(img);
      std::string why;
      std::string outcome;
      if (auto f = occt::fix_shape(result, images, opt.fix_time_limit_s, why)) {
        result = f->shape;
        std::vector<std::pair<TopoDS_Shape, int>> fixed;
        for (const auto& [img, i] : f->images) fixed.emplace_back(img, piece_images[i].second);
        piece_images = std::move(fixed);
        out.valid = BRepCheck_Analyzer(result).IsValid();
        outcome = std::string("ShapeFix_Shape after the exact construction: ") +
                  (out.valid ? "valid after repair" : "still invalid");
      } else {
        outcome = why + " on the exact construction, which is kept as it is";
      }
      out.repair += (out.repair.empty() ? "" : "; ") + outcome;
    }
    out.closed = closed;
    out.shape = make_shape(result);
    // 7. Faces, edges and mass properties of the result.
    TopTools_IndexedMapOfShape result_faces;
    TopExp::MapShapes(result, TopAbs_FACE, result_faces);
    std::vector<double> got(result_faces.Extent(), 0), expect(result_faces.Extent(), 0);
    out.faces.resize(result_faces.Extent());
    for (const auto& [img, k] : piece_images) {
      const int r = result_faces.FindIndex(img) - 1;
      if (r < 0) continue;
      const int s = boundary_piece[k];
      out.faces[r].source = origin[s];
      got[r] += ev[s].points;
      expect[r] += ev[s].expected;
    }
    for (int r = 0; r < result_faces.Extent(); ++r) {
      GProp_GProps g;
      BRepGProp::SurfaceProperties(result_faces(r + 1), g);
      SolidResultFace& rf = out.faces[r];
      rf.area = g.Mass();
      if (rf.source < 0) {
        const TopoDS_Face& face = TopoDS::Face(result_faces(r + 1));
        TopLoc_Location loc;
        const auto it = origin_of_surface.find(BRep_Tool::Surface(face, loc).get());
        if (it != origin_of_surface.end())
          rf.source = it->second;
        else
          rf.source = nearest_surface(face, faces, 1e-6 * box.diagonal().norm());
      }
      if (expect[r] == 0 && rf.source >= 0)  // its pieces' history was lost (ShapeFix rebuilt it):
        for (int s : boundary_piece)         // the support of its surface's pieces on the boundary
          if (origin[s] == rf.source) {
            got[r] += ev[s].points;
            expect[r] += ev[s].expected;
          }
      rf.support = expect[r] > 0 ? std::min(1.0, got[r] / expect[r]) : 0;
      rf.inferred = rf.support < opt.min_support;
    }
    TopTools_IndexedDataMapOfShapeListOfShape result_edges;
    TopExp::MapShapesAndAncestors(result, TopAbs_EDGE, TopAbs_FACE, result_edges);
    for (int e = 1; e <= result_edges.Extent(); ++e) {
      const TopoDS_Edge& edge = TopoDS::Edge(result_edges.FindKey(e));
      if (BRep_Tool::Degenerated(edge)) continue;
      std::vector<TopoDS_Face> adj;
      for (const TopoDS_Shape& f : result_edges(e))
        if (std::none_of(adj.begin(), adj.end(),
                         [&f](const TopoDS_Face& a) { return a.IsSame(f); }))
          adj.push_back(TopoDS::Face(f));
      if (adj.size() != 2) continue;  // seams of periodic faces
      SolidEdge se;
      se.face_a = out.faces[result_faces.FindIndex(adj[0]) - 1].source;
      se.face_b = out.faces[result_faces.FindIndex(adj[1]) - 1].source;
      const Vec3 n0 = normal_at_edge(edge, adj[0]), n1 = normal_at_edge(edge, adj[1]);
      se.kind = n0.dot(n1) > std::cos(1.0 * std::numbers::pi / 180) ? EdgeKind::kTangent
                                                                    : EdgeKind::kExact;
      GProp_GProps g;
      BRepGProp::LinearProperties(edge, g);
      se.length = g.Mass();
      out.edges.push_back(se);
    }
    out.mass = mass_properties(out.shape);
    if (out.mass.volume < 0) {
      out.shape = make_shape(result.Reversed());
      out.mass = mass_properties(out.shape);
    }
    if (!closed) out.note = "the inside cells' boundary is not closed";
    // Shells that close but cancel (one read inside out) bound nothing: no solid.
    if (closed && !(out.mass.volume > 1e-9 * std::pow(box.diagonal().norm(), 3))) {
      out.closed = false;
      out.note = "the inside cells' boundary encloses no volume";
    }
  } catch (const Standard_Failure& e) {
    out = SolidResult{};
    out.note = std::string("OCCT failed while building the solid: ") + e.GetMessageString();
  }
  return out;
}

}  // namespace

SolidResult build_solid(const std::vector<SolidFace>& faces, const SolidOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  SolidResult r = build_solid_once(faces, opt, 0);
  if (!r.shape.is_null() && r.valid && r.closed) return r;
  // Near-coincident intersections (noisy fits meeting at grazing angles) can defeat the exact
  // boolean: once more with a fuzzy tolerance of 1e-5 of the scan's size.
  Eigen::AlignedBox3d box;
  for (const SolidFace& f : faces)
    for (const Vec3& p : f.points) box.extend(p);
  SolidOptions again = opt;
  if (r.unify_failed) again.unify_time_limit_s = 0;
  if (opt.time_limit_s > 0) {  // the retry has what the first try left of the time limit
    again.time_limit_s =
        opt.time_limit_s -
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (again.time_limit_s <= 0) return r;
    again.unify_time_limit_s = std::min(again.unify_time_limit_s, again.time_limit_s);
  }
  SolidResult fuzzy = build_solid_once(faces, again, 1e-5 * box.diagonal().norm());
  fuzzy.unify_failed = fuzzy.unify_failed || r.unify_failed;
  if (!fuzzy.shape.is_null() && fuzzy.valid && fuzzy.closed) {
    fuzzy.repair += std::string(fuzzy.repair.empty() ? "" : "; ") +
                    "boolean with a fuzzy tolerance (" + r.note + ")";
    return fuzzy;
  }
  return r;
}

}  // namespace c2c
