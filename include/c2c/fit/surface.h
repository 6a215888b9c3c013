// The surfaces cloud2cad fits: plane, sphere, cylinder, cone and torus, and a B-spline where none
// of them explains the points, each with signed orthogonal distance (positive on the side the
// normal points to), unit normal, projection and its CAD parameters (the report schema of
// ARCHITECTURE.md).
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace c2c {

// Ordered by complexity: model selection prefers the lower kind. B-splines come last: a face is one
// only where no analytic kind explains its points.
enum class SurfaceKind { kPlane, kSphere, kCylinder, kCone, kTorus, kBSpline };

std::string kind_name(SurfaceKind k);  // "plane", "sphere", ...
// Degrees of freedom: 3, 4, 5, 6, 7; a B-spline's depend on its poles (at least 16, one bicubic
// patch).
int parameter_count(SurfaceKind k);
// Simpler means fewer curvatures that are not zero: plane 0, cylinder 1, cone 2, sphere 3, torus 4,
// B-spline 5.
int curvature_rank(SurfaceKind k);

struct Plane {
  Eigen::Vector3d point;   // a point on the plane (the fitted points' centroid)
  Eigen::Vector3d normal;  // unit
};

struct Sphere {
  Eigen::Vector3d center;
  double radius;
};

struct Cylinder {
  Eigen::Vector3d axis_point;  // the point of the axis closest to the fitted points' centroid
  Eigen::Vector3d axis_dir;    // unit
  double radius;
};

// One nappe: points at apex + t * axis_dir with t > 0, at distance t * tan(half_angle).
struct Cone {
  Eigen::Vector3d apex;
  Eigen::Vector3d axis_dir;  // unit, from the apex into the cone
  double half_angle;         // radians, in (0, pi/2)
};

struct Torus {
  Eigen::Vector3d center;
  Eigen::Vector3d axis_dir;  // unit
  double major_radius;       // centre to tube centre
  double minor_radius;       // tube radius
};

// A free-form surface: a bicubic B-spline height field over a base plane,
//   p(u, v) = origin + u u_axis + v v_axis + h(u, v) n,   n = u_axis x v_axis,
// with clamped knot vectors (end knots repeated kDegree + 1 times) over the domain
// [knots_u(0), knots_u(end)] x [knots_v(0), knots_v(end)]. Its poles in space, origin + a_i u_axis
// + b_j v_axis + heights(i, j) n at the knots' Greville abscissae a_i, b_j, make it exactly a CAD
// B-spline surface (STEP's B_SPLINE_SURFACE_WITH_KNOTS). Distances are measured to the nearest
// point of the domain's patch (a point beyond the border, to the border). Normals point to n's
// side.
struct BSpline {
  static constexpr int kDegree = 3;
  using Knots = Eigen::Array<double, 1, Eigen::Dynamic>;
  Eigen::Vector3d origin;
  Eigen::Vector3d u_axis;  // unit, orthogonal to v_axis
  Eigen::Vector3d v_axis;
  Knots knots_u;
  Knots knots_v;
  Eigen::MatrixXd heights;  // (knots_u.size() - kDegree - 1) x (knots_v.size() - kDegree - 1)
};

using Surface = std::variant<Plane, Sphere, Cylinder, Cone, Torus, BSpline>;

SurfaceKind kind_of(const Surface& s);

// Signed orthogonal distance; for the cone, the distance to the nappe's generating lines (exact
// for points whose foot lies on the nappe, the region fitting uses).
double signed_distance(const Surface& s, const Eigen::Vector3d& p);
Eigen::Vector3d surface_normal(const Surface& s, const Eigen::Vector3d& p);  // unit, outward
Eigen::Vector3d project(const Surface& s, const Eigen::Vector3d& p);         // foot point

// The canonical form of s for these points: plane point at the centroid's foot, cylinder axis
// point nearest the centroid, plane / cylinder / torus directions with their largest component
// positive (a cone's axis keeps its sense: it points into the cone). Same surface, one spelling.
Surface canonical(const Surface& s, std::span<const Eigen::Vector3d> points);

// Orthonormal u, v completing the unit vector a to a right-handed frame (u, v, a).
void orthonormal_frame(const Eigen::Vector3d& a, Eigen::Vector3d& u, Eigen::Vector3d& v);

}  // namespace c2c
