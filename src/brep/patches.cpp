#include "c2c/brep/patches.h"

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepGProp.hxx>
#include <BRep_Builder.hxx>
#include <Eigen/Geometry>
#include <GProp_GProps.hxx>
#include <Standard_Failure.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Wire.hxx>
#include <algorithm>
#include <cmath>
#include <gp_Pln.hxx>
#include <numbers>

#include "c2c/core/convex_hull.h"
#include "occt_geometry.h"
#include "occt_shape.h"

namespace c2c {

namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kTwoPi = 2 * std::numbers::pi;

using occt::dir;
using occt::pnt;

// Smallest angular interval [lo, hi] (hi may exceed 2 pi) containing all the angles.
std::pair<double, double> angle_range(std::vector<double> a) {
  for (double& x : a) x = std::fmod(std::fmod(x, kTwoPi) + kTwoPi, kTwoPi);
  std::sort(a.begin(), a.end());
  double gap = a.front() + kTwoPi - a.back();
  std::size_t start = 0;
  for (std::size_t i = 1; i < a.size(); ++i)
    if (a[i] - a[i - 1] > gap) {
      gap = a[i] - a[i - 1];
      start = i;
    }
  const double lo = a[start];
  const double hi = start == 0 ? a.back() : a[start - 1] + kTwoPi;
  if (gap < 1e-3) return {0, kTwoPi};  // all round
  return {lo, hi};
}

TopoDS_Face patch(const Surface& s, const std::vector<Vec3>& pts) {
  return std::visit(
      [&s, &pts](const auto& x) -> TopoDS_Face {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Plane>) {
          Vec3 u, v;
          orthonormal_frame(x.normal, u, v);
          std::vector<Eigen::Vector2d> uv;
          for (const auto& p : pts) uv.emplace_back(u.dot(p - x.point), v.dot(p - x.point));
          const auto hull = convex_hull(uv);
          if (hull.size() < 3) return {};
          BRepBuilderAPI_MakePolygon poly;
          for (const auto& h : hull) poly.Add(pnt(x.point + h.x() * u + h.y() * v));
          poly.Close();
          BRepBuilderAPI_MakeFace f(gp_Pln(pnt(x.point), dir(x.normal)), poly.Wire());
          return f.IsDone() ? f.Face() : TopoDS_Face();
        } else {
          const Handle(Geom_Surface) surf = occt::geom_surface(x);
          std::vector<double> us, vs;
          for (const auto& p : pts) {
            double a, b;
            occt::surface_uv(s, surf, p, a, b);
            us.push_back(a);
            vs.push_back(b);
          }
          double u0, u1, v0, v1;
          if constexpr (std::is_same_v<T, BSpline>) {  // no periodic direction
            std::tie(u0, u1) = std::pair(*std::min_element(us.begin(), us.end()),
                                         *std::max_element(us.begin(), us.end()));
          } else {
            std::tie(u0, u1) = angle_range(us);
          }
          if constexpr (std::is_same_v<T, Torus>) {
            std::tie(v0, v1) = angle_range(vs);
          } else {
            v0 = *std::min_element(vs.begin(), vs.end());
            v1 = *std::max_element(vs.begin(), vs.end());
          }
          if (!(v1 > v0) || !(u1 > u0)) return {};
          BRepBuilderAPI_MakeFace f(surf, u0, u1, v0, v1, 1e-7);
          return f.IsDone() ? f.Face() : TopoDS_Face();
        }
      },
      s);
}

}  // namespace

PatchResult build_patches(const std::vector<Surface>& surfaces,
                          const std::vector<std::vector<Vec3>>& points) {
  silence_occt_messages();
  PatchResult out;
  BRep_Builder b;
  TopoDS_Compound comp;
  b.MakeCompound(comp);
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    double area = 0;
    try {
      if (points[i].size() >= 3) {
        const TopoDS_Face f = patch(surfaces[i], points[i]);
        if (!f.IsNull()) {
          b.Add(comp, f);
          GProp_GProps props;
          BRepGProp::SurfaceProperties(f, props);
          area = props.Mass();
        }
      }
    } catch (const Standard_Failure&) {
      area = 0;  // no patch for this face; the report shows area 0
    }
    out.areas.push_back(area);
  }
  out.shape = make_shape(comp);
  return out;
}

}  // namespace c2c
