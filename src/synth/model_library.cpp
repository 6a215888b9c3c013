#include "c2c/synth/model_library.h"

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepFilletAPI_MakeChamfer.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <BRep_Tool.hxx>
#include <ShapeUpgrade_UnifySameDomain.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <functional>
#include <gp_Ax2.hxx>
#include <numbers>

#include "c2c/core/error.h"
#include "c2c/export/write_shape.h"
#include "complex_models.h"
#include "free_form_models.h"
#include "model_tools.h"
#include "occt_shape.h"

namespace c2c::synth {

namespace {

using detail::axis_z;
using detail::clean;
using detail::straight_edges;

using Builder = std::function<TopoDS_Shape()>;

gp_Ax2 axis(double x, double y, double z, double dx, double dy, double dz) {
  return gp_Ax2(gp_Pnt(x, y, z), gp_Dir(dx, dy, dz));
}
TopoDS_Shape box(double x, double y, double z, double dx, double dy, double dz) {
  return BRepPrimAPI_MakeBox(gp_Pnt(x, y, z), dx, dy, dz).Shape();
}
TopoDS_Shape cyl(const gp_Ax2& a, double r, double h) {
  return BRepPrimAPI_MakeCylinder(a, r, h).Shape();
}
TopoDS_Shape cut(const TopoDS_Shape& a, const TopoDS_Shape& b) {
  return BRepAlgoAPI_Cut(a, b).Shape();
}
TopoDS_Shape fuse(const TopoDS_Shape& a, const TopoDS_Shape& b) {
  return BRepAlgoAPI_Fuse(a, b).Shape();
}

TopoDS_Shape fillet(const TopoDS_Shape& s, double r, const std::vector<TopoDS_Edge>& edges) {
  BRepFilletAPI_MakeFillet f(s);
  for (const auto& e : edges) f.Add(r, e);
  return f.Shape();
}

TopoDS_Shape fillet_all(const TopoDS_Shape& s, double r) {
  BRepFilletAPI_MakeFillet f(s);
  for (TopExp_Explorer e(s, TopAbs_EDGE); e.More(); e.Next()) f.Add(r, TopoDS::Edge(e.Current()));
  return f.Shape();
}

TopoDS_Shape chamfer_all(const TopoDS_Shape& s, double d) {
  BRepFilletAPI_MakeChamfer c(s);
  for (TopExp_Explorer e(s, TopAbs_EDGE); e.More(); e.Next()) c.Add(d, TopoDS::Edge(e.Current()));
  return c.Shape();
}

struct Entry {
  ModelInfo info;
  Builder build;
};

const std::vector<Entry>& analytic_entries() {
  constexpr double kPi = std::numbers::pi;
  static const std::vector<Entry> all = {
      {{"block", "60 x 40 x 20 block"}, [] { return box(0, 0, 0, 60, 40, 20); }},
      {{"block_through_hole", "block with a through hole"},
       [] { return cut(box(0, 0, 0, 60, 40, 20), cyl(axis_z(30, 20, -1), 8, 22)); }},
      {{"block_blind_hole", "block with a flat-bottomed blind hole"},
       [] { return cut(box(0, 0, 0, 60, 40, 20), cyl(axis_z(30, 20, 8), 8, 13)); }},
      {{"counterbore", "block with a counterbored hole"},
       [] {
         TopoDS_Shape s = cut(box(0, 0, 0, 60, 40, 20), cyl(axis_z(30, 20, -1), 6, 22));
         return cut(s, cyl(axis_z(30, 20, 14), 11, 7));
       }},
      {{"countersink", "plate with a countersunk (conical) hole"},
       [] {
         TopoDS_Shape s = cut(box(0, 0, 0, 60, 40, 12), cyl(axis_z(30, 20, -1), 5, 14));
         return cut(s, BRepPrimAPI_MakeCone(axis_z(30, 20, 7), 5, 11, 5.001).Shape());
       }},
      {{"boss_plate", "plate with a cylindrical boss"},
       [] { return fuse(box(0, 0, 0, 80, 60, 10), cyl(axis_z(40, 30, 10), 12, 15)); }},
      {{"slot_block", "block with a round-ended through slot"},
       [] {
         TopoDS_Shape s = cut(box(0, 0, 0, 80, 40, 15), box(25, 15, -1, 30, 10, 17));
         s = cut(s, cyl(axis_z(25, 20, -1), 5, 17));
         return clean(cut(s, cyl(axis_z(55, 20, -1), 5, 17)));
       }},
      {{"chamfered_block", "block with every edge chamfered"},
       [] { return chamfer_all(box(0, 0, 0, 50, 40, 30), 4); }},
      {{"filleted_block", "block whose vertical edges are rounded (tangent cylinders)"},
       [] {
         const TopoDS_Shape b = box(0, 0, 0, 60, 40, 20);
         return fillet(b, 8, straight_edges(b, gp_Dir(0, 0, 1)));
       }},
      {{"rounded_block", "block with every edge rounded (cylinders, sphere corners)"},
       [] { return fillet_all(box(0, 0, 0, 50, 40, 30), 5); }},
      {{"sphere", "sphere of radius 25"},
       [] { return BRepPrimAPI_MakeSphere(gp_Pnt(0, 0, 0), 25).Shape(); }},
      {{"dome", "cylinder capped by a hemisphere"},
       [] {
         return clean(fuse(cyl(axis_z(0, 0, 0), 20, 25),
                           BRepPrimAPI_MakeSphere(axis_z(0, 0, 25), 20, 0, kPi / 2).Shape()));
       }},
      {{"grooved_shaft", "shaft with a round (toroidal) groove"},
       [] {
         return cut(cyl(axis_z(0, 0, 0), 10, 80),
                    BRepPrimAPI_MakeTorus(axis_z(0, 0, 40), 11, 3).Shape());
       }},
      {{"stepped_shaft", "two-diameter shaft with a chamfered end (cone)"},
       [] {
         TopoDS_Shape s = fuse(cyl(axis_z(0, 0, 0), 15, 30), cyl(axis_z(0, 0, 30), 10, 27));
         s = fuse(s, BRepPrimAPI_MakeCone(axis_z(0, 0, 57), 10, 7, 3).Shape());
         return clean(s);
       }},
      {{"pipe", "straight tube"},
       [] { return cut(cyl(axis_z(0, 0, 0), 20, 60), cyl(axis_z(0, 0, -1), 15, 62)); }},
      {{"elbow", "quarter-turn pipe elbow (tori)"},
       [] {
         const gp_Ax2 a = axis_z(0, 0, 0);
         return cut(BRepPrimAPI_MakeTorus(a, 40, 10, kPi / 2).Shape(),
                    BRepPrimAPI_MakeTorus(a, 40, 7, kPi / 2).Shape());
       }},
      {{"doorknob", "revolved knob: stem, conical neck, spherical knob"},
       [] {
         TopoDS_Shape s = fuse(cyl(axis_z(0, 0, 0), 8, 30),
                               BRepPrimAPI_MakeCone(axis_z(0, 0, 30), 8, 14, 10).Shape());
         return clean(fuse(s, BRepPrimAPI_MakeSphere(gp_Pnt(0, 0, 52), 16).Shape()));
       }},
      {{"wrench", "flat wrench-like plate: round ends, two holes, an open jaw"},
       [] {
         TopoDS_Shape s = fuse(box(0, -10, 0, 120, 20, 6), cyl(axis_z(0, 0, 0), 18, 6));
         s = fuse(s, cyl(axis_z(120, 0, 0), 15, 6));
         s = cut(s, cyl(axis_z(0, 0, -1), 8, 8));
         s = cut(s, box(110, -6, -1, 30, 12, 8));
         return clean(cut(s, cyl(axis_z(60, 0, -1), 4, 8)));
       }},
      {{"frustum", "truncated cone"},
       [] { return BRepPrimAPI_MakeCone(axis_z(0, 0, 0), 30, 15, 40).Shape(); }},
      {{"near_tangent", "block with a cylinder rising 0.5 mm above its top face (near-tangent)"},
       [] {
         return clean(fuse(box(0, 0, 0, 60, 40, 20), cyl(axis(0, 28, 8, 1, 0, 0), 12.5, 60)));
       }},
      {{"l_bracket", "L-bracket of two perpendicular plates, a hole in each"},
       [] {
         TopoDS_Shape s = fuse(box(0, 0, 0, 60, 40, 8), box(0, 0, 0, 8, 40, 50));
         s = cut(s, cyl(axis_z(35, 20, -1), 5, 10));
         return clean(cut(s, cyl(axis(-1, 20, 30, 1, 0, 0), 5, 10)));
       }},
      {{"washer", "flat washer"},
       [] { return cut(cyl(axis_z(0, 0, 0), 20, 4), cyl(axis_z(0, 0, -1), 8, 6)); }},
      {{"flange", "disc with a hub, a bore and four bolt holes"},
       [] {
         TopoDS_Shape s = fuse(cyl(axis_z(0, 0, 0), 40, 10), cyl(axis_z(0, 0, 10), 20, 15));
         s = cut(s, cyl(axis_z(0, 0, -1), 10, 27));
         for (int k = 0; k < 4; ++k) {
           const double a = kPi / 2 * k + kPi / 4;
           s = cut(s, cyl(axis_z(30 * std::cos(a), 30 * std::sin(a), -1), 4, 12));
         }
         return clean(s);
       }},
      {{"tee", "two perpendicular cylinders joined (pipe tee, solid)"},
       [] {
         return clean(fuse(cyl(axis(-40, 0, 0, 1, 0, 0), 10, 80), cyl(axis_z(0, 0, 0), 10, 40)));
       }},
      {{"torus_ring", "full torus"},
       [] { return BRepPrimAPI_MakeTorus(axis_z(0, 0, 0), 30, 8).Shape(); }},
      {{"capsule", "cylinder with hemispherical ends"},
       [] {
         TopoDS_Shape s = fuse(cyl(axis_z(0, 0, 0), 12, 40),
                               BRepPrimAPI_MakeSphere(gp_Pnt(0, 0, 40), 12).Shape());
         return clean(fuse(s, BRepPrimAPI_MakeSphere(gp_Pnt(0, 0, 0), 12).Shape()));
       }},
      {{"cone_pocket", "block with a conical pocket"},
       [] {
         return cut(box(0, 0, 0, 60, 60, 30),
                    BRepPrimAPI_MakeCone(axis_z(30, 30, 10), 0.001, 18, 20.001).Shape());
       }},
      {{"cylinder", "plain cylinder"}, [] { return cyl(axis_z(0, 0, 0), 20, 50); }},
  };
  return all;
}

// Free-form parts (issue 22), after the analytic ones: their B-spline faces have no analytic
// ground truth.
const std::vector<Entry> kFreeForm = {
    {{"panel", "block under a swelling B-spline top", true}, detail::panel},
    {{"knob", "cylinder under a B-spline cap", true}, detail::knob},
    {{"bottle", "bottle: body, lofted B-spline shoulder, neck", true}, detail::bottle},
    {{"blade", "twisted, cambered slab between two B-spline sheets", true}, detail::blade},
    {{"variable_blend", "block with one edge rounded from radius 4 to 12", true},
     detail::variable_blend},
    {{"duct", "solid tube swept along a bent spine", true}, detail::duct},
};

// The tier of many faces (issue 23), last: each name ends in its face count.
const std::vector<Entry> kComplex = {
    {{"hole_plate_10", "plate with 4 through holes (10 faces)", false, true},
     [] { return detail::hole_plate(4); }},
    {{"hole_plate_50", "plate with 44 through holes (50 faces)", false, true},
     [] { return detail::hole_plate(44); }},
    {{"hole_plate_100", "plate with 94 through holes (100 faces)", false, true},
     [] { return detail::hole_plate(94); }},
    {{"hole_plate_200", "plate with 194 through holes (200 faces)", false, true},
     [] { return detail::hole_plate(194); }},
    {{"hole_plate_400", "plate with 394 through holes (400 faces)", false, true},
     [] { return detail::hole_plate(394); }},
    {{"pocket_plate_105", "plate with 11 pockets, their corners rounded (105 faces)", false, true},
     [] { return detail::pocket_plate(11); }},
    {{"pocket_plate_204", "plate with 22 pockets, their corners rounded (204 faces)", false, true},
     [] { return detail::pocket_plate(22); }},
    {{"boss_plate_101", "plate with 19 chamfered, bored bosses (101 faces)", false, true},
     [] { return detail::boss_plate(19); }},
    {{"boss_plate_201", "plate with 39 chamfered, bored bosses (201 faces)", false, true},
     [] { return detail::boss_plate(39); }},
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> all = [] {
    std::vector<Entry> v = analytic_entries();
    v.insert(v.end(), kFreeForm.begin(), kFreeForm.end());
    v.insert(v.end(), kComplex.begin(), kComplex.end());
    return v;
  }();
  return all;
}

}  // namespace

const std::vector<ModelInfo>& model_library() {
  static const std::vector<ModelInfo> infos = [] {
    std::vector<ModelInfo> v;
    for (const Entry& e : entries()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

Shape build_model(const std::string& name) {
  for (const Entry& e : entries())
    if (e.info.name == name) {
      try {
        return make_shape(e.build());
      } catch (const Standard_Failure& f) {
        throw Error(ErrorCode::kInternal,
                    "model " + name + ": OpenCASCADE failed: " + f.GetMessageString());
      }
    }
  throw Error(ErrorCode::kUsage, "no model named '" + name + "' in the library");
}

std::vector<std::filesystem::path> write_model_library(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  std::filesystem::create_directories(dir);
  for (const ModelInfo& m : model_library()) {
    out.push_back(dir / (m.name + ".step"));
    write_shape(out.back(), build_model(m.name));
  }
  return out;
}

gp_Ax2 detail::axis_z(double x, double y, double z) {
  return gp_Ax2(gp_Pnt(x, y, z), gp_Dir(0, 0, 1));
}

std::vector<TopoDS_Edge> detail::straight_edges(const TopoDS_Shape& s, const gp_Dir& d,
                                                const std::function<bool(const gp_Pnt&)>& where) {
  std::vector<TopoDS_Edge> out;
  for (TopExp_Explorer e(s, TopAbs_EDGE); e.More(); e.Next()) {
    const TopoDS_Edge& edge = TopoDS::Edge(e.Current());
    double f, l;
    Handle(Geom_Curve) c = BRep_Tool::Curve(edge, f, l);
    if (c.IsNull()) continue;
    const gp_Pnt a = c->Value(f), b = c->Value(l), m = c->Value((f + l) / 2);
    const gp_Vec v(a, b);
    if (v.Magnitude() < 1e-9 || std::abs(gp_Dir(v).Dot(d)) < 0.999) continue;
    if (gp_Vec(a, m).Crossed(gp_Vec(a, b)).Magnitude() > 1e-9) continue;  // not a line
    if (!where || where(m)) out.push_back(edge);
  }
  return out;
}

TopoDS_Shape detail::clean(const TopoDS_Shape& s) {
  ShapeUpgrade_UnifySameDomain u(s, Standard_True, Standard_True, Standard_False);
  u.Build();
  return u.Shape();
}

}  // namespace c2c::synth
