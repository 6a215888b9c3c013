#include "arrangement.h"

#include <BOPAlgo_MakerVolume.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepClass3d_SolidClassifier.hxx>
#include <BRepGProp.hxx>
#include <BRepTools.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box2d.hxx>
#include <Eigen/Geometry>
#include <GProp_GProps.hxx>
#include <Message_ProgressIndicator.hxx>
#include <Message_ProgressScope.hxx>
#include <Precision.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_DataMapOfShapeInteger.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "c2c/core/deadline.h"
#include "guarded_occt.h"
#include "min_cut.h"
#include "occt_geometry.h"

namespace c2c::detail {

namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kTwoPi = 2 * std::numbers::pi;

// The surface of f over its points' parameter range plus its reach (full turns for periodic
// directions, whole spheres and tori, a B-spline's whole domain): large enough to meet its
// neighbours across a gap.
TopoDS_Face extended_face(const SolidFace& f, const Handle(Geom_Surface) & g, double reach,
                          const std::vector<Vec3>& corners, bool span_box) {
  double u0 = 0, u1 = kTwoPi, v0 = 0, v1 = kTwoPi;
  const SurfaceKind kind = kind_of(f.surface);
  // A face spans its points plus its reach; with span_box (or without points) also the scan's
  // bounding box, where an unseen neighbour may meet it.
  std::vector<Vec3> extent;
  if (span_box || f.points.empty()) extent = corners;
  extent.insert(extent.end(), f.points.begin(), f.points.end());
  if (kind == SurfaceKind::kSphere) {
    v0 = -std::numbers::pi / 2;
    v1 = std::numbers::pi / 2;
  } else if (kind == SurfaceKind::kBSpline) {
    g->Bounds(u0, u1, v0, v1);  // the fit's domain already reaches past its points
  } else if (kind != SurfaceKind::kTorus) {
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (const Vec3& p : extent) {
      double uv[2];
      occt::surface_uv(f.surface, g, p, uv[0], uv[1]);
      for (int k = 0; k < 2; ++k) {
        lo[k] = std::min(lo[k], uv[k]);
        hi[k] = std::max(hi[k], uv[k]);
      }
    }
    v0 = lo[1] - reach;
    v1 = hi[1] + reach;
    if (kind == SurfaceKind::kPlane) {
      u0 = lo[0] - reach;
      u1 = hi[0] + reach;
    }
    if (kind == SurfaceKind::kCone) v0 = std::max(v0, 0.0);
  }
  BRepBuilderAPI_MakeFace mf(g, u0, u1, v0, v1, 1e-7);
  return mf.IsDone() ? mf.Face() : TopoDS_Face();
}

// How far a face's surface reaches past its points: half the points' extent, to meet its
// neighbours across the band the segmentation left between them, and at least 10 point
// spacings (a narrow face, a fillet's strip, reaches past the gap its boundary noise leaves), up
// to the margin; the margin without points. A small face of a part with hundreds (a pocket's
// wall next to the next pocket's) thus meets its near neighbours without crossing every other
// face: pocket_plate_204's arrangement had 652 cells with the margin everywhere, 230 with it.
double reach(const SolidFace& f, double margin, const SolidOptions& opt) {
  constexpr double kOwnShare = 0.5, kSpacings = 10;
  if (f.points.empty()) return margin;
  Eigen::AlignedBox3d own;
  for (const Vec3& p : f.points) own.extend(p);
  const double spacing = 1 / std::sqrt(opt.density);
  return std::min(margin, std::max(kOwnShare * own.diagonal().norm(), kSpacings * spacing));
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

// Lets the boolean give up past its deadline.
class BooleanBreak : public Message_ProgressIndicator {
 public:
  explicit BooleanBreak(const Deadline& deadline) : deadline_(deadline) {}
  Standard_Boolean UserBreak() override { return deadline_.passed(); }
  void Show(const Message_ProgressScope&, const Standard_Boolean) override {}

 private:
  Deadline deadline_;
};

// The minimum cut that labels the cells inside (source) or outside (sink, with the exterior),
// with sense[i] = -1 reading face i's normals reversed: its cost, infinite when no cell is
// inside (everything outside satisfies reversed evidence as well as inside-out: no alternative).
double cut_cells(const Arrangement& a, const std::vector<PieceEvidence>& ev,
                 const std::vector<int>& sense, std::vector<bool>* inside) {
  const int S = a.cells, T = a.cells + 1;
  MinCut cut(a.cells + 2);
  for (std::size_t s = 0; s < a.occ.size(); ++s) {
    const PieceEvidence& e = ev[s];
    const double agree = a.origin[s] >= 0 ? sense[a.origin[s]] * e.agree : 0;
    const double missing = std::max(0.0, e.expected - e.points);
    for (const Occurrence& o : a.occ[s]) {
      const double w = o.face.Orientation() == TopAbs_REVERSED ? -agree : agree;
      if (w > 0) cut.add(S, o.cell, w, true);
      if (w < 0) cut.add(o.cell, T, -w, true);
    }
    if (a.occ[s].size() == 2) cut.add(a.occ[s][0].cell, a.occ[s][1].cell, missing);
    if (a.occ[s].size() == 1) cut.add(a.occ[s][0].cell, T, missing, true);
  }
  const std::vector<bool> side = cut.source_side(S, T);
  if (inside) *inside = side;
  const bool any = std::find(side.begin(), side.begin() + a.cells, true) != side.begin() + a.cells;
  return any ? cut.flow() : std::numeric_limits<double>::infinity();
}

}  // namespace

// (OCCT 7.6 ignores the tolerance. When no ray from the infinite point gives an answer the state
// is ON, and the solid stays a cell, as before; a classifier that throws leaves it a cell too.)
bool is_exterior(const TopoDS_Shape& solid) {
  try {
    BRepClass3d_SolidClassifier outside(solid);
    outside.PerformInfinitePoint(Precision::Confusion());
    return outside.State() == TopAbs_IN;
  } catch (const Standard_Failure&) {
    return false;
  }
}

std::optional<Arrangement> arrange(const std::vector<SolidFace>& faces, const SolidOptions& opt,
                                   double fuzzy, double margin, const std::vector<Vec3>& corners,
                                   std::string& note) {
  Arrangement a;
  std::vector<TopoDS_Shape> args;
  std::vector<int> face_of_arg;  // the input face each argument extends (some extend to none)
  for (std::size_t i = 0; i < faces.size(); ++i) {
    a.geoms.push_back(occt::geom_surface(faces[i].surface, faces[i].points));
    a.origin_of_surface[a.geoms.back().get()] = static_cast<int>(i);
    const TopoDS_Face f = extended_face(faces[i], a.geoms.back(), reach(faces[i], margin, opt),
                                        corners, opt.span_box);
    if (f.IsNull()) continue;
    args.push_back(f);
    face_of_arg.push_back(static_cast<int>(i));
  }
  std::vector<int> arg_of_face(faces.size(), -1);
  for (std::size_t k = 0; k < face_of_arg.size(); ++k)
    arg_of_face[face_of_arg[k]] = static_cast<int>(k);
  // The boolean checks its progress indicator's break only between its own stages, not inside
  // the nested one it runs on the section edges (merging coincident vertices of 80
  // near-coplanar planes there took 14 minutes past a 12-s limit), so it runs in a guarded
  // child, killed when the limit has passed; each piece's argument comes back with it. The
  // child runs it on one thread: the TBB workers OCCT's parallel loops would use do not exist
  // after a fork.
  const double seconds = opt.time_limit_s > 0 ? opt.time_limit_s : 0;
  auto make_volume = [&](const TopoDS_Shape&, const std::vector<TopoDS_Shape>& in) {
    BOPAlgo_MakerVolume mv;
    TopTools_ListOfShape list;
    for (const TopoDS_Shape& f : in) list.Append(f);
    mv.SetArguments(list);
    mv.SetRunParallel(seconds <= 0);
    mv.SetIntersect(true);
    mv.SetAvoidInternalShapes(true);  // dangling pieces inside a cell bound nothing
    if (fuzzy > 0) mv.SetFuzzyValue(fuzzy);
    const Handle(BooleanBreak) deadline = new BooleanBreak(Deadline::limit(seconds));
    mv.Perform(deadline->Start());
    if (mv.HasErrors())
      throw std::runtime_error(deadline->UserBreak() ? "it ran out of time"
                                                     : "the extended surfaces did not arrange");
    occt::Images r{mv.Shape(), {}};
    for (TopExp_Explorer e(r.shape, TopAbs_FACE); e.More(); e.Next()) {
      TopLoc_Location loc;
      const auto it =
          a.origin_of_surface.find(BRep_Tool::Surface(TopoDS::Face(e.Current()), loc).get());
      if (it != a.origin_of_surface.end() && arg_of_face[it->second] >= 0)
        r.images.emplace_back(e.Current(), arg_of_face[it->second]);
    }
    return r;
  };
  std::optional<occt::Images> volume;
  if (seconds > 0) {
    std::string why;
    // A second past the limit: the boolean's own break answers first where it can.
    volume = occt::run_guarded("the boolean arrangement", make_volume, TopoDS_Shape(), args,
                               seconds + 1, why);
    if (!volume) {
      note = why;
      return std::nullopt;
    }
  } else {
    try {
      volume = make_volume(TopoDS_Shape(), args);
    } catch (const std::runtime_error& e) {
      note = std::string("the boolean arrangement failed: ") + e.what();
      return std::nullopt;
    }
  }
  // The pieces' surfaces, read back from the child, stand for their input faces too.
  TopTools_DataMapOfShapeInteger origin_of_face;
  for (const auto& [f, k] : volume->images) {
    origin_of_face.Bind(f, face_of_arg[k]);
    TopLoc_Location loc;
    a.origin_of_surface[BRep_Tool::Surface(TopoDS::Face(f), loc).get()] = face_of_arg[k];
  }
  for (TopExp_Explorer c(volume->shape, TopAbs_SOLID); c.More(); c.Next()) {
    // The boolean can hand back the space outside the others as one more solid, bounded by the
    // outer pieces read inside out (a pocket plate whose pocket wall went missing): that is the
    // exterior, not a cell, and the pieces it shares bound one cell each.
    if (is_exterior(c.Current())) continue;
    for (TopExp_Explorer e(c.Current(), TopAbs_FACE); e.More(); e.Next()) {
      const TopoDS_Face f = TopoDS::Face(e.Current());
      if (f.Orientation() != TopAbs_FORWARD && f.Orientation() != TopAbs_REVERSED) continue;
      const int idx = a.pieces.Add(f) - 1;
      if (idx == static_cast<int>(a.occ.size())) {
        a.occ.emplace_back();
        a.origin.push_back(origin_of_face.IsBound(f) ? origin_of_face.Find(f) : -1);
      }
      a.occ[idx].push_back({a.cells, f});
    }
    ++a.cells;
  }
  return a;
}

std::vector<PieceEvidence> gather_evidence(const Arrangement& a,
                                           const std::vector<SolidFace>& faces,
                                           const SolidOptions& opt) {
  std::vector<std::vector<int>> pieces_of(faces.size());
  for (std::size_t s = 0; s < a.origin.size(); ++s)
    if (a.origin[s] >= 0) pieces_of[a.origin[s]].push_back(static_cast<int>(s));
  std::vector<PieceEvidence> ev(a.origin.size());
  for (std::size_t s = 0; s < a.origin.size(); ++s) {
    GProp_GProps g;
    BRepGProp::SurfaceProperties(a.pieces(static_cast<int>(s) + 1), g);
    ev[s].area = g.Mass();
    const bool contact = a.origin[s] >= 0 && faces[a.origin[s]].contact;
    ev[s].expected = contact ? 0 : ev[s].area * opt.density;
  }
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const auto& pts = faces[i].points;
    if (pts.empty() || pieces_of[i].empty()) continue;
    // A piece's classifier is built when a point first falls in its parameter box: a face
    // split into hundreds of pieces (a plane crossing many others) tests each point against
    // the few whose box holds it. (A point within the classifier's ON band of an edge, just
    // outside the box, now counts for the piece across it or none.)
    std::vector<std::optional<BRepTopAdaptor_FClass2d>> cls(pieces_of[i].size());
    std::vector<Bnd_Box2d> box(pieces_of[i].size());
    for (std::size_t j = 0; j < box.size(); ++j) {
      double u0, u1, v0, v1;
      BRepTools::UVBounds(TopoDS::Face(a.pieces(pieces_of[i][j] + 1)), u0, u1, v0, v1);
      box[j].Update(u0, v0, u1, v1);
      box[j].Enlarge(1e-9);
    }
    const std::size_t stride = std::max<std::size_t>(1, pts.size() / opt.max_points_per_face);
    const double scale = static_cast<double>(stride);
    std::size_t last = 0;
    for (std::size_t k = 0; k < pts.size(); k += stride) {
      double u, v;
      occt::surface_uv(faces[i].surface, a.geoms[i], pts[k], u, v);
      const gp_Pnt2d uv(u, v);
      // Points of one face cluster: try the piece that took the previous point first.
      for (std::size_t t = 0; t < cls.size(); ++t) {
        const std::size_t j = (last + t) % cls.size();
        if (box[j].IsOut(uv)) continue;
        if (!cls[j]) cls[j].emplace(TopoDS::Face(a.pieces(pieces_of[i][j] + 1)), 1e-9);
        const TopAbs_State st = cls[j]->Perform(uv, Standard_False);
        if (st != TopAbs_IN && st != TopAbs_ON) continue;
        PieceEvidence& e = ev[pieces_of[i][j]];
        e.points += scale;
        const double d = surface_normal_at(a.geoms[i], u, v).dot(faces[i].normals[k]);
        e.agree += d > 0 ? scale : (d < 0 ? -scale : 0);
        last = j;
        break;
      }
    }
  }
  return ev;
}

// Normals oriented by propagation can come out reversed on a whole face (across a sharp edge, or
// on the bore of a thin-walled pipe): flip the one face whose flip makes the evidence most
// consistent with some labelling, while that helps. The steepest step, not the first that helps:
// flipping the pipe's outer wall first also helps, and then no single flip leads to the labelling
// that explains every face. One face at a time: all faces flipped together read the evidence
// inside out, which a partial scan's unsupported boundary can make look cheaper, and the
// orientation's overall sense is trusted.
std::vector<bool> label_cells(const Arrangement& a, const std::vector<PieceEvidence>& ev,
                              const std::vector<SolidFace>& faces, int& flipped) {
  constexpr double kClearGain = 0.98;  // a flip must lower the cut by 2% (not a rounding tie)
  std::vector<int> sense(faces.size(), 1);
  double energy = cut_cells(a, ev, sense, nullptr);
  for (std::size_t step = 0; step < faces.size(); ++step) {
    int best = -1;
    double best_energy = kClearGain * energy;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      if (faces[f].points.empty()) continue;
      sense[f] = -sense[f];
      const double e = cut_cells(a, ev, sense, nullptr);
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
  flipped = static_cast<int>(std::count(sense.begin(), sense.end(), -1));
  std::vector<bool> inside;
  cut_cells(a, ev, sense, &inside);
  return inside;
}

}  // namespace c2c::detail
