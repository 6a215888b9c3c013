#include "occt_geometry.h"

#include <ElSLib.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_ConicalSurface.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_Plane.hxx>
#include <Geom_SphericalSurface.hxx>
#include <Geom_ToroidalSurface.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_HArray1OfInteger.hxx>
#include <TColStd_HArray1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <algorithm>
#include <cmath>
#include <gp_Ax3.hxx>
#include <numbers>
#include <vector>

#include "c2c/fit/bspline.h"

namespace c2c::occt {

namespace {

// A clamped knot vector as OCCT spells it: distinct knots and their multiplicities.
void distinct_knots(const BSpline::Knots& k, Handle(TColStd_HArray1OfReal) & knots,
                    Handle(TColStd_HArray1OfInteger) & mults) {
  std::vector<double> value;
  std::vector<int> mult;
  for (double t : k) {
    if (!value.empty() && t == value.back()) {
      ++mult.back();
    } else {
      value.push_back(t);
      mult.push_back(1);
    }
  }
  knots = new TColStd_HArray1OfReal(1, static_cast<int>(value.size()));
  mults = new TColStd_HArray1OfInteger(1, static_cast<int>(value.size()));
  for (std::size_t i = 0; i < value.size(); ++i) {
    knots->SetValue(static_cast<int>(i) + 1, value[i]);
    mults->SetValue(static_cast<int>(i) + 1, mult[i]);
  }
}

Handle(Geom_Surface) bspline_surface(const BSpline& s) {
  const int nu = static_cast<int>(s.heights.rows()), nv = static_cast<int>(s.heights.cols());
  TColgp_Array2OfPnt poles(1, nu, 1, nv);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) poles.SetValue(i + 1, j + 1, pnt(pole(s, i, j)));
  Handle(TColStd_HArray1OfReal) uk, vk;
  Handle(TColStd_HArray1OfInteger) um, vm;
  distinct_knots(s.knots_u, uk, um);
  distinct_knots(s.knots_v, vk, vm);
  return new Geom_BSplineSurface(poles, uk->Array1(), vk->Array1(), um->Array1(), vm->Array1(),
                                 BSpline::kDegree, BSpline::kDegree);
}

// The seam's direction about `axis` through `origin`: the frame's own (x) without points, else the
// middle of the widest angle between the points' directions (an even subsample of them).
gp_Dir seam_direction(const Eigen::Vector3d& origin, const Eigen::Vector3d& axis,
                      std::span<const Eigen::Vector3d> points) {
  constexpr std::size_t kSample = 4096;
  constexpr double kTwoPi = 2 * std::numbers::pi;
  Eigen::Vector3d x, y;
  orthonormal_frame(axis, x, y);
  std::vector<double> angle;
  const std::size_t stride = std::max<std::size_t>(1, points.size() / kSample);
  for (std::size_t k = 0; k < points.size(); k += stride) {
    const Eigen::Vector3d d = points[k] - origin;
    angle.push_back(std::atan2(d.dot(y), d.dot(x)));
  }
  if (angle.empty()) return dir(x);
  std::sort(angle.begin(), angle.end());
  double gap = angle.front() + kTwoPi - angle.back();
  double at = angle.back() + gap / 2;
  for (std::size_t k = 0; k + 1 < angle.size(); ++k)
    if (angle[k + 1] - angle[k] > gap) {
      gap = angle[k + 1] - angle[k];
      at = angle[k] + gap / 2;
    }
  return dir(std::cos(at) * x + std::sin(at) * y);
}

}  // namespace

Handle(Geom_Surface) geom_surface(const Surface& s, std::span<const Eigen::Vector3d> points) {
  return std::visit(
      [points](const auto& x) -> Handle(Geom_Surface) {
        using T = std::decay_t<decltype(x)>;
        Eigen::Vector3d u, v;
        if constexpr (std::is_same_v<T, Plane>) {
          orthonormal_frame(x.normal, u, v);
          return new Geom_Plane(gp_Ax3(pnt(x.point), dir(x.normal), dir(u)));
        } else if constexpr (std::is_same_v<T, Sphere>) {
          const Eigen::Vector3d z(0, 0, 1);
          return new Geom_SphericalSurface(
              gp_Ax3(pnt(x.center), dir(z), seam_direction(x.center, z, points)), x.radius);
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          return new Geom_CylindricalSurface(
              gp_Ax3(pnt(x.axis_point), dir(x.axis_dir),
                     seam_direction(x.axis_point, x.axis_dir, points)),
              x.radius);
        } else if constexpr (std::is_same_v<T, Cone>) {
          return new Geom_ConicalSurface(
              gp_Ax3(pnt(x.apex), dir(x.axis_dir), seam_direction(x.apex, x.axis_dir, points)),
              x.half_angle, 0.0);
        } else if constexpr (std::is_same_v<T, Torus>) {
          return new Geom_ToroidalSurface(
              gp_Ax3(pnt(x.center), dir(x.axis_dir), seam_direction(x.center, x.axis_dir, points)),
              x.major_radius, x.minor_radius);
        } else {
          return bspline_surface(x);
        }
      },
      s);
}

void surface_uv(const Surface& s, const Handle(Geom_Surface) & g, const Eigen::Vector3d& p,
                double& u, double& v) {
  if (const auto* b = std::get_if<BSpline>(&s)) {  // g has b's parameters
    const Eigen::Vector2d f = foot_parameters(*b, p);
    u = f[0];
    v = f[1];
    return;
  }
  const gp_Pnt q = pnt(p);
  if (auto pl = Handle(Geom_Plane)::DownCast(g)) {
    ElSLib::Parameters(pl->Pln(), q, u, v);
  } else if (auto cy = Handle(Geom_CylindricalSurface)::DownCast(g)) {
    ElSLib::Parameters(cy->Cylinder(), q, u, v);
  } else if (auto co = Handle(Geom_ConicalSurface)::DownCast(g)) {
    ElSLib::Parameters(co->Cone(), q, u, v);
  } else if (auto sp = Handle(Geom_SphericalSurface)::DownCast(g)) {
    ElSLib::Parameters(sp->Sphere(), q, u, v);
  } else if (auto to = Handle(Geom_ToroidalSurface)::DownCast(g)) {
    ElSLib::Parameters(to->Torus(), q, u, v);
  } else {
    throw Standard_Failure("surface_uv: not a surface geom_surface makes");
  }
}

}  // namespace c2c::occt
