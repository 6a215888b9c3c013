#include "c2c/brep/solid.h"

#include <BRepAdaptor_Surface.hxx>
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
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>

#include "arrangement.h"
#include "c2c/core/deadline.h"
#include "c2c/core/error.h"
#include "c2c/core/union_find.h"
#include "guarded_occt.h"
#include "merge_pieces.h"
#include "occt_geometry.h"
#include "occt_shape.h"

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

using detail::Arrangement;
using detail::Occurrence;
using detail::PieceEvidence;
using Vec3 = Eigen::Vector3d;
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

// 3b. No voids: a range scan sees only a part's outside, so an outside cell that no path
// through outside cells joins to the arrangement's exterior (a piece with one cell) is a void no
// point can have shown (a misfit sphere inside a boss): it is inside.
void fill_voids(const Arrangement& a, std::vector<bool>& inside) {
  std::vector<std::vector<int>> next(a.cells);  // outside neighbours through a shared piece
  std::vector<bool> open(a.cells, false);
  for (const std::vector<Occurrence>& occ : a.occ) {
    if (occ.size() == 1) open[occ.front().cell] = true;
    for (const Occurrence& p : occ)
      for (const Occurrence& q : occ)
        if (p.cell != q.cell && !inside[p.cell] && !inside[q.cell]) next[p.cell].push_back(q.cell);
  }
  std::vector<int> stack;
  for (int c = 0; c < a.cells; ++c)
    if (open[c] && !inside[c]) stack.push_back(c);
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    for (int d : next[c])
      if (!open[d]) {
        open[d] = true;
        stack.push_back(d);
      }
  }
  for (int c = 0; c < a.cells; ++c)
    if (!inside[c] && !open[c]) inside[c] = true;
}

// 3c. One body: the inside cells joined through the pieces between two of them form bodies; a
// part is the body whose boundary holds the most points, and the others (a fragment the
// surfaces cut off beside the part, a ball of one misfit sphere) leave the inside. Returns how
// many bodies left.
int keep_one_body(const Arrangement& a, const std::vector<PieceEvidence>& ev,
                  std::vector<bool>& inside) {
  UnionFind body(a.cells);
  std::vector<double> held(a.cells, 0);  // per body's root: the points on its boundary
  for (const std::vector<Occurrence>& occ : a.occ) {
    int first = -1;
    for (const Occurrence& o : occ)
      if (inside[o.cell] && first < 0)
        first = o.cell;
      else if (inside[o.cell])
        body.join(first, o.cell);
  }
  for (std::size_t s = 0; s < a.occ.size(); ++s) {
    int in = -1, n_in = 0;
    for (const Occurrence& o : a.occ[s])
      if (inside[o.cell]) ++n_in, in = o.cell;
    if (n_in == 1) held[body.find(in)] += ev[s].points;
  }
  int part = -1, bodies = 0;
  for (int c = 0; c < a.cells; ++c)
    if (inside[c] && body.find(c) == c) {
      ++bodies;
      if (part < 0 || held[c] > held[part]) part = c;
    }
  for (int c = 0; c < a.cells; ++c)
    if (inside[c] && body.find(c) != part) inside[c] = false;
  return std::max(0, bodies - 1);
}

// 4. The boundary of the inside cells: the pieces with an inside cell on exactly one side, one
// shell per connected component.
struct Boundary {
  std::vector<TopoDS_Face> faces;
  std::vector<int> piece;  // per face: its piece
  TopoDS_Shape shape;      // the solid, or a compound of one solid per shell
  bool closed = true;      // every shell is
};

std::vector<int> boundary_pieces(const Arrangement& a, const std::vector<bool>& inside,
                                 std::vector<TopoDS_Face>& faces) {
  std::vector<int> piece;
  for (std::size_t s = 0; s < a.occ.size(); ++s) {
    int in = -1, n_in = 0;
    for (std::size_t k = 0; k < a.occ[s].size(); ++k)
      if (inside[a.occ[s][k].cell]) {
        ++n_in;
        in = static_cast<int>(k);
      }
    if (n_in != 1) continue;
    faces.push_back(a.occ[s][in].face);
    piece.push_back(static_cast<int>(s));
  }
  return piece;
}

void make_shells(Boundary& b) {
  BRep_Builder builder;
  TopoDS_Compound all;
  builder.MakeCompound(all);
  for (const auto& f : b.faces) builder.Add(all, f);
  TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
  TopExp::MapShapesAndAncestors(all, TopAbs_EDGE, TopAbs_FACE, edge_faces);
  TopTools_IndexedMapOfShape face_index;
  for (const auto& f : b.faces) face_index.Add(f);
  UnionFind connected(b.faces.size());
  for (int e = 1; e <= edge_faces.Extent(); ++e) {
    int first = -1;
    for (const TopoDS_Shape& f : edge_faces(e)) {
      const int k = face_index.FindIndex(f) - 1;
      if (first < 0)
        first = k;
      else
        connected.join(k, first);
    }
  }
  std::map<int, TopoDS_Shell> shells;
  for (std::size_t k = 0; k < b.faces.size(); ++k) {
    auto [it, fresh] = shells.try_emplace(connected.find(static_cast<int>(k)));
    if (fresh) builder.MakeShell(it->second);
    builder.Add(it->second, b.faces[k]);
  }
  TopoDS_Compound solids;
  builder.MakeCompound(solids);
  TopoDS_Shape single;
  for (auto& [root, shell] : shells) {
    shell.Closed(BRep_Tool::IsClosed(shell));
    b.closed = b.closed && shell.Closed();
    TopoDS_Solid solid;
    builder.MakeSolid(solid);
    builder.Add(solid, shell);
    builder.Add(solids, solid);
    single = solid;
  }
  b.shape = shells.size() == 1 ? single : TopoDS_Shape(solids);
}

// 5. Pieces of one surface merged (merge_pieces.h) and an invalid result repaired: the result,
// with each of its face images' boundary face; out's valid and repair say what happened.
struct Merged {
  TopoDS_Shape shape;
  std::vector<std::pair<TopoDS_Shape, int>> images;  // result face, boundary face index
};

Merged merge_and_repair(const Boundary& b, const SolidOptions& opt, SolidResult& out) {
  const detail::PieceMerge pm = detail::merge_pieces(b.faces);
  Boundary joined;
  joined.faces = pm.faces;
  make_shells(joined);
  Merged m{joined.shape, {}};
  for (std::size_t k = 0; k < b.faces.size(); ++k)
    m.images.emplace_back(pm.faces[pm.face_of[k]], static_cast<int>(k));
  if (pm.kept_groups > 0)
    out.repair = "faces of one surface left in pieces on " + std::to_string(pm.kept_groups) +
                 " surfaces (their edges did not chain into one valid face)";
  if (pm.faces.size() < b.faces.size() && !BRepCheck_Analyzer(m.shape).IsValid() &&
      BRepCheck_Analyzer(b.shape).IsValid()) {
    m = Merged{b.shape, {}};
    for (std::size_t k = 0; k < b.faces.size(); ++k)
      m.images.emplace_back(b.faces[k], static_cast<int>(k));
    out.repair = "faces of one surface left in pieces (merged, they made no valid solid)";
  }
  out.valid = BRepCheck_Analyzer(m.shape).IsValid();
  if (out.valid) return m;
  // The faces ShapeFix rebuilt keep their pieces' evidence: follow its history.
  std::vector<TopoDS_Shape> images;
  for (const auto& [img, k] : m.images) images.push_back(img);
  std::string why;
  std::string outcome;
  if (auto f = occt::fix_shape(m.shape, images, opt.fix_time_limit_s, why)) {
    m.shape = f->shape;
    std::vector<std::pair<TopoDS_Shape, int>> fixed;
    for (const auto& [img, i] : f->images) fixed.emplace_back(img, m.images[i].second);
    m.images = std::move(fixed);
    out.valid = BRepCheck_Analyzer(m.shape).IsValid();
    outcome = std::string("ShapeFix_Shape after the exact construction: ") +
              (out.valid ? "valid after repair" : "still invalid");
  } else {
    outcome = why + " on the exact construction, which is kept as it is";
  }
  out.repair += (out.repair.empty() ? "" : "; ") + outcome;
  return m;
}

// 5b. OCCT accepts edges and vertices of any tolerance, but a shape whose edges meet only within
// more than the scan's point spacing (1 / sqrt(density)) is no exact solid (a near-tangent
// intersection the boolean closed by widening them: 11 mm on a 70-mm part), and other programs read
// it back as a different one (FreeCAD's STEP import: 3% more volume): it is not called valid.
void hold_tolerances(const TopoDS_Shape& shape, const SolidOptions& opt, SolidResult& out) {
  if (!out.valid) return;
  const double worst = largest_tolerance(shape);
  const double spacing = 1 / std::sqrt(opt.density);  // the spacing the density implies
  if (worst <= spacing) return;
  out.valid = false;
  std::ostringstream why;
  why << "not valid: its edges meet only within " << worst << ", over the point spacing "
      << spacing;
  out.repair += (out.repair.empty() ? "" : "; ") + why.str();
}

// 6. The result's faces: the input face each lies on and the share of its expected points
// found on it.
std::vector<SolidResultFace> result_faces(const Merged& m, const Boundary& b, const Arrangement& a,
                                          const std::vector<PieceEvidence>& ev,
                                          const std::vector<SolidFace>& faces, double tol,
                                          const SolidOptions& opt) {
  TopTools_IndexedMapOfShape shapes;
  TopExp::MapShapes(m.shape, TopAbs_FACE, shapes);
  std::vector<double> got(shapes.Extent(), 0), expect(shapes.Extent(), 0);
  std::vector<SolidResultFace> out(shapes.Extent());
  for (const auto& [img, k] : m.images) {
    const int r = shapes.FindIndex(img) - 1;
    if (r < 0) continue;
    const int s = b.piece[k];
    out[r].source = a.origin[s];
    got[r] += ev[s].points;
    expect[r] += ev[s].expected;
  }
  for (int r = 0; r < shapes.Extent(); ++r) {
    GProp_GProps g;
    BRepGProp::SurfaceProperties(shapes(r + 1), g);
    SolidResultFace& rf = out[r];
    rf.area = g.Mass();
    if (rf.source < 0) {
      const TopoDS_Face& face = TopoDS::Face(shapes(r + 1));
      TopLoc_Location loc;
      const auto it = a.origin_of_surface.find(BRep_Tool::Surface(face, loc).get());
      rf.source = it != a.origin_of_surface.end() ? it->second : nearest_surface(face, faces, tol);
    }
    if (expect[r] == 0 && rf.source >= 0)  // its pieces' history was lost (ShapeFix rebuilt it):
      for (int s : b.piece)                // the support of its surface's pieces on the boundary
        if (a.origin[s] == rf.source) {
          got[r] += ev[s].points;
          expect[r] += ev[s].expected;
        }
    rf.support = expect[r] > 0 ? std::min(1.0, got[r] / expect[r]) : 0;
    rf.inferred = rf.support < opt.min_support;
  }
  return out;
}

// 7. The result's edges between two faces (not the seams of periodic faces), exact or tangent.
std::vector<SolidEdge> result_edges(const TopoDS_Shape& result,
                                    const std::vector<SolidResultFace>& faces) {
  TopTools_IndexedMapOfShape shapes;
  TopExp::MapShapes(result, TopAbs_FACE, shapes);
  TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
  TopExp::MapShapesAndAncestors(result, TopAbs_EDGE, TopAbs_FACE, edge_faces);
  constexpr double kTangentDeg = 1;  // faces' normals this close across an edge: G1 contact
  std::vector<SolidEdge> out;
  for (int e = 1; e <= edge_faces.Extent(); ++e) {
    const TopoDS_Edge& edge = TopoDS::Edge(edge_faces.FindKey(e));
    if (BRep_Tool::Degenerated(edge)) continue;
    std::vector<TopoDS_Face> adj;
    for (const TopoDS_Shape& f : edge_faces(e))
      if (std::none_of(adj.begin(), adj.end(), [&f](const TopoDS_Face& a) { return a.IsSame(f); }))
        adj.push_back(TopoDS::Face(f));
    if (adj.size() != 2) continue;
    SolidEdge se;
    se.face_a = faces[shapes.FindIndex(adj[0]) - 1].source;
    se.face_b = faces[shapes.FindIndex(adj[1]) - 1].source;
    const Vec3 n0 = normal_at_edge(edge, adj[0]), n1 = normal_at_edge(edge, adj[1]);
    se.kind = n0.dot(n1) > std::cos(kTangentDeg * std::numbers::pi / 180) ? EdgeKind::kTangent
                                                                          : EdgeKind::kExact;
    GProp_GProps g;
    BRepGProp::LinearProperties(edge, g);
    se.length = g.Mass();
    out.push_back(se);
  }
  return out;
}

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
  const double diagonal = box.diagonal().norm();
  const double margin = opt.margin > 0 ? opt.margin : 0.15 * diagonal;
  const Deadline deadline = Deadline::limit(opt.time_limit_s);
  try {
    const std::optional<Arrangement> a =
        detail::arrange(faces, opt, fuzzy, margin, corners, out.note);
    if (!a) return out;
    // Finished in the boolean's grace second, past the limit: the evidence, the labelling and
    // a repair would take seconds more (the mug: 3.3 s), beyond the stage's time.
    if (deadline.passed()) {
      out.note = "the boolean arrangement finished past its time limit";
      return out;
    }
    out.cells = a->cells;
    if (a->cells == 0) {
      out.note = "the surfaces enclose no volume (the scan does not surround the part)";
      return out;
    }
    const std::vector<PieceEvidence> ev = detail::gather_evidence(*a, faces, opt);
    std::vector<bool> inside = detail::label_cells(*a, ev, faces, out.flipped_faces);
    fill_voids(*a, inside);
    out.dropped_bodies = keep_one_body(*a, ev, inside);
    Boundary b;
    b.piece = boundary_pieces(*a, inside, b.faces);
    for (int c = 0; c < a->cells; ++c) out.inside_cells += inside[c];
    double seen = 0, on_boundary = 0;
    for (const SolidFace& f : faces) seen += static_cast<double>(f.points.size());
    for (int s : b.piece) on_boundary += ev[s].points;
    out.explained = seen > 0 ? std::min(1.0, on_boundary / seen) : 0;
    if (b.faces.empty()) {
      out.note = "no cell of the arrangement is supported as inside by the oriented points";
      return out;
    }
    make_shells(b);
    const Merged m = merge_and_repair(b, opt, out);
    hold_tolerances(m.shape, opt, out);
    out.closed = b.closed;
    out.shape = make_shape(m.shape);
    out.faces = result_faces(m, b, *a, ev, faces, 1e-6 * diagonal, opt);
    out.edges = result_edges(m.shape, out.faces);
    out.mass = mass_properties(out.shape);
    if (out.mass.volume < 0) {
      out.shape = make_shape(m.shape.Reversed());
      out.mass = mass_properties(out.shape);
    }
    if (!b.closed) out.note = "the inside cells' boundary is not closed";
    // Shells that close but cancel (one read inside out) bound nothing: no solid.
    if (b.closed && !(out.mass.volume > 1e-9 * std::pow(diagonal, 3))) {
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

MassProperties mass_properties(const Shape& shape) {
  MassProperties m;
  if (shape.is_null()) return m;
  const TopoDS_Shape& s = shape.impl().shape;
  GProp_GProps area;
  BRepGProp::SurfaceProperties(s, area, kMassPrecision);
  m.area = area.Mass();
  if (TopExp_Explorer(s, TopAbs_SOLID).More()) {
    GProp_GProps vol;
    BRepGProp::VolumeProperties(solids_of(s), vol, kMassPrecision);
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

SolidResult build_solid(const std::vector<SolidFace>& faces, const SolidOptions& opt) {
  const Deadline deadline = Deadline::limit(opt.time_limit_s);
  SolidResult r = build_solid_once(faces, opt, 0);
  if (!r.shape.is_null() && r.valid && r.closed) return r;
  // Near-coincident intersections (noisy fits meeting at grazing angles) can defeat the exact
  // boolean: once more with a fuzzy tolerance of 1e-5 of the scan's size.
  Eigen::AlignedBox3d box;
  for (const SolidFace& f : faces)
    for (const Vec3& p : f.points) box.extend(p);
  SolidOptions again = opt;
  if (deadline.limited()) {  // the retry has what the first try left of the time limit
    again.time_limit_s = deadline.seconds_left();
    if (again.time_limit_s <= 0) return r;
  }
  SolidResult fuzzy = build_solid_once(faces, again, 1e-5 * box.diagonal().norm());
  if (!fuzzy.shape.is_null() && fuzzy.valid && fuzzy.closed) {
    fuzzy.repair += std::string(fuzzy.repair.empty() ? "" : "; ") +
                    "boolean with a fuzzy tolerance (" + r.note + ")";
    return fuzzy;
  }
  return r;
}

}  // namespace c2c
