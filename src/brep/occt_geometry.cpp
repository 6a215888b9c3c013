#include "occt_geometry.h"

#include <ElSLib.hxx>
#include <Geom_ConicalSurface.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_Plane.hxx>
#include <Geom_SphericalSurface.hxx>
#include <Geom_ToroidalSurface.hxx>
#include <Standard_Failure.hxx>
#include <gp_Ax3.hxx>

namespace c2c::occt {

Handle(Geom_Surface) geom_surface(const Surface& s) {
  return std::visit(
      [](const auto& x) -> Handle(Geom_Surface) {
        using T = std::decay_t<decltype(x)>;
        Eigen::Vector3d u, v;
        if constexpr (std::is_same_v<T, Plane>) {
          orthonormal_frame(x.normal, u, v);
          return new Geom_Plane(gp_Ax3(pnt(x.point), dir(x.normal), dir(u)));
        } else if constexpr (std::is_same_v<T, Sphere>) {
          return new Geom_SphericalSurface(gp_Ax3(pnt(x.center), gp_Dir(0, 0, 1), gp_Dir(1, 0, 0)),
                                           x.radius);
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          orthonormal_frame(x.axis_dir, u, v);
          return new Geom_CylindricalSurface(gp_Ax3(pnt(x.axis_point), dir(x.axis_dir), dir(u)),
                                             x.radius);
        } else if constexpr (std::is_same_v<T, Cone>) {
          orthonormal_frame(x.axis_dir, u, v);
          return new Geom_ConicalSurface(gp_Ax3(pnt(x.apex), dir(x.axis_dir), dir(u)), x.half_angle,
                                         0.0);
        } else {
          orthonormal_frame(x.axis_dir, u, v);
          return new Geom_ToroidalSurface(gp_Ax3(pnt(x.center), dir(x.axis_dir), dir(u)),
                                          x.major_radius, x.minor_radius);
        }
      },
      s);
}

void surface_uv(const Handle(Geom_Surface) & g, const Eigen::Vector3d& p, double& u, double& v) {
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
    throw Standard_Failure("surface_uv: not an elementary surface");
  }
}

}  // namespace c2c::occt
