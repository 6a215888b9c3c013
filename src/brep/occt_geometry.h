// Internal to brep: c2c surfaces as OCCT geometry, and back from a point to its surface parameters.
#pragma once
#include <Eigen/Core>
#include <Geom_Surface.hxx>
#include <gp_Dir.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>
#include <span>

#include "c2c/fit/surface.h"

namespace c2c::occt {

inline gp_Pnt pnt(const Eigen::Vector3d& v) { return gp_Pnt(v.x(), v.y(), v.z()); }
inline gp_Dir dir(const Eigen::Vector3d& v) { return gp_Dir(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d vec(const gp_XYZ& p) { return {p.X(), p.Y(), p.Z()}; }

// The surface in the frame every brep function uses: axis-symmetric kinds on (origin, axis, u of
// orthonormal_frame); spheres with the z axis; cones with reference radius 0 at the apex, so that
// v runs along the generatrix from the apex; B-splines as Geom_BSplineSurface on their own
// parameters. Given the face's points, the seam (u = 0) of a cylinder, cone, sphere or torus is
// turned about the axis into the middle of the widest angle the points leave free, so that a face
// that is no full turn about the axis does not cross it (a torus's seam round its tube, v = 0 on
// the outer equator, stays where it is).
Handle(Geom_Surface) geom_surface(const Surface& s, std::span<const Eigen::Vector3d> points = {});

// Parameters (u, v) of the foot of p on g = geom_surface(s); u in [0, 2 pi) for periodic
// directions.
void surface_uv(const Surface& s, const Handle(Geom_Surface) & g, const Eigen::Vector3d& p,
                double& u, double& v);

}  // namespace c2c::occt
