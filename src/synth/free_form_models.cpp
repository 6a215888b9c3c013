#include "free_form_models.h"

#include <BRepAlgoAPI_Common.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepOffsetAPI_MakePipe.hxx>
#include <BRepOffsetAPI_ThruSections.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeHalfSpace.hxx>
#include <BRep_Tool.hxx>
#include <GeomAPI_PointsToBSpline.hxx>
#include <GeomAPI_PointsToBSplineSurface.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Precision.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <cmath>
#include <functional>
#include <gp_Ax2.hxx>
#include <gp_Circ.hxx>
#include <numbers>

#include "model_tools.h"

namespace c2c::synth::detail {

namespace {

constexpr double kPi = std::numbers::pi;
using Height = std::function<double(double, double)>;

// The B-spline through z = h(x, y) on a 25 x 25 grid over [x0, x1] x [y0, y1].
TopoDS_Face height_face(const Height& h, double x0, double x1, double y0, double y1) {
  constexpr int n = 25;
  TColStd_Array2OfReal z(1, n, 1, n);
  const double dx = (x1 - x0) / (n - 1), dy = (y1 - y0) / (n - 1);
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= n; ++j) z.SetValue(i, j, h(x0 + (i - 1) * dx, y0 + (j - 1) * dy));
  GeomAPI_PointsToBSplineSurface fit;
  fit.Init(z, x0, dx, y0, dy, 3, 3, GeomAbs_C2, 1e-4);
  return BRepBuilderAPI_MakeFace(fit.Surface(), Precision::Confusion()).Face();
}

// The part of `stock` below (or above) z = h(x, y); h spans a margin past the stock.
TopoDS_Shape cut_by_height(const TopoDS_Shape& stock, const Height& h, double x0, double x1,
                           double y0, double y1, bool keep_below) {
  const TopoDS_Face f = height_face(h, x0, x1, y0, y1);
  const double xm = (x0 + x1) / 2, ym = (y0 + y1) / 2;
  const gp_Pnt side(xm, ym, h(xm, ym) + (keep_below ? -1000 : 1000));
  return BRepAlgoAPI_Common(stock, BRepPrimAPI_MakeHalfSpace(f, side).Solid()).Shape();
}

TopoDS_Wire circle(double z, double r) {
  const gp_Circ c(axis_z(0, 0, z), r);
  return BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(c).Edge()).Wire();
}

}  // namespace

TopoDS_Shape panel() {
  const Height h = [](double x, double y) {
    return 20 + 6 * std::sin(kPi * x / 80) * std::cos(kPi * (y - 30) / 90) + 0.02 * x;
  };
  return cut_by_height(BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), 80, 60, 40).Shape(), h, -10, 90, -10,
                       70, true);
}

TopoDS_Shape knob() {
  const Height h = [](double x, double y) {
    return 25 + 9 * std::exp(-(x * x + y * y) / 120) + 0.05 * x;
  };
  const TopoDS_Shape stock = BRepPrimAPI_MakeCylinder(axis_z(0, 0, 0), 15, 45).Shape();
  return cut_by_height(stock, h, -20, 20, -20, 20, true);
}

TopoDS_Shape bottle() {
  BRepOffsetAPI_ThruSections loft(Standard_True, Standard_False);
  loft.AddWire(circle(50, 20));
  loft.AddWire(circle(58, 17));
  loft.AddWire(circle(64, 11));
  loft.AddWire(circle(70, 7));
  loft.Build();
  const gp_Ax2 z0 = axis_z(0, 0, 0), z70 = axis_z(0, 0, 70);
  TopoDS_Shape s = BRepAlgoAPI_Fuse(BRepPrimAPI_MakeCylinder(z0, 20, 50).Shape(), loft.Shape());
  s = BRepAlgoAPI_Fuse(s, BRepPrimAPI_MakeCylinder(z70, 7, 15).Shape());
  return clean(s);
}

TopoDS_Shape blade() {
  // Twisted along x (0 to 0.35 rad over 100 mm) and cambered across (3 mm over 30 mm).
  const Height top = [](double x, double y) {
    return 3 + (y - 15) * std::tan(0.35 * x / 100) + 3 * std::sin(kPi * y / 30);
  };
  const Height bottom = [&top](double x, double y) { return top(x, y) - 6; };
  TopoDS_Shape s = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, -30), 100, 30, 60).Shape();
  s = cut_by_height(s, top, -10, 110, -10, 40, true);
  return cut_by_height(s, bottom, -10, 110, -10, 40, false);
}

TopoDS_Shape variable_blend() {
  const TopoDS_Shape b = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), 60, 40, 30).Shape();
  BRepFilletAPI_MakeFillet f(b);
  for (TopExp_Explorer e(b, TopAbs_EDGE); e.More(); e.Next()) {
    const TopoDS_Edge& edge = TopoDS::Edge(e.Current());
    const gp_Pnt a = BRep_Tool::Pnt(TopExp::FirstVertex(edge));
    const gp_Pnt c = BRep_Tool::Pnt(TopExp::LastVertex(edge));
    // The vertical edge at x = 60, y = 40.
    if (std::abs(a.X() - 60) < 1e-9 && std::abs(c.X() - 60) < 1e-9 && std::abs(a.Y() - 40) < 1e-9 &&
        std::abs(c.Y() - 40) < 1e-9) {
      f.Add(4, 12, edge);
      break;
    }
  }
  return f.Shape();
}

TopoDS_Shape duct() {
  TColgp_Array1OfPnt spine_points(1, 5);
  spine_points.SetValue(1, gp_Pnt(0, 0, 0));
  spine_points.SetValue(2, gp_Pnt(20, 5, 10));
  spine_points.SetValue(3, gp_Pnt(40, 20, 15));
  spine_points.SetValue(4, gp_Pnt(55, 40, 12));
  spine_points.SetValue(5, gp_Pnt(60, 60, 5));
  const Handle(Geom_BSplineCurve) spine = GeomAPI_PointsToBSpline(spine_points).Curve();
  const TopoDS_Wire path = BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(spine).Edge()).Wire();
  gp_Pnt p0;
  gp_Vec t0;
  spine->D1(spine->FirstParameter(), p0, t0);
  const gp_Ax2 start(p0, gp_Dir(t0));
  const TopoDS_Wire w =
      BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(gp_Circ(start, 10)).Edge()).Wire();
  return BRepOffsetAPI_MakePipe(path, BRepBuilderAPI_MakeFace(w).Face()).Shape();
}

}  // namespace c2c::synth::detail
