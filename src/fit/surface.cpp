#include "c2c/fit/surface.h"

#include <Eigen/Geometry>
#include <cmath>

#include "c2c/fit/bspline.h"

namespace c2c {

std::string kind_name(SurfaceKind k) {
  switch (k) {
    case SurfaceKind::kPlane:
      return "plane";
    case SurfaceKind::kSphere:
      return "sphere";
    case SurfaceKind::kCylinder:
      return "cylinder";
    case SurfaceKind::kCone:
      return "cone";
    case SurfaceKind::kTorus:
      return "torus";
    case SurfaceKind::kBSpline:
      return "bspline";
  }
  return "unknown";
}

int parameter_count(SurfaceKind k) {
  return k == SurfaceKind::kBSpline ? 16 : 3 + static_cast<int>(k);
}

int curvature_rank(SurfaceKind k) {
  switch (k) {
    case SurfaceKind::kPlane:
      return 0;
    case SurfaceKind::kCylinder:
      return 1;
    case SurfaceKind::kCone:
      return 2;
    case SurfaceKind::kSphere:
      return 3;
    case SurfaceKind::kTorus:
      return 4;
    case SurfaceKind::kBSpline:
      return 5;
  }
  return 5;
}

SurfaceKind kind_of(const Surface& s) { return static_cast<SurfaceKind>(s.index()); }

void orthonormal_frame(const Eigen::Vector3d& a, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  u = a.unitOrthogonal();
  v = a.cross(u);
}

namespace {

// Radial unit vector from an axis through p (any unit vector orthogonal to the axis when p is on
// it).
Eigen::Vector3d radial(const Eigen::Vector3d& w, const Eigen::Vector3d& a, double& rho, double& h) {
  h = w.dot(a);
  Eigen::Vector3d q = w - h * a;
  rho = q.norm();
  return rho > 0 ? Eigen::Vector3d(q / rho) : a.unitOrthogonal();
}

}  // namespace

double signed_distance(const Surface& s, const Eigen::Vector3d& p) {
  return std::visit(
      [&p](const auto& x) -> double {
        using T = std::decay_t<decltype(x)>;
        double rho, h;
        if constexpr (std::is_same_v<T, Plane>) {
          return x.normal.dot(p - x.point);
        } else if constexpr (std::is_same_v<T, Sphere>) {
          return (p - x.center).norm() - x.radius;
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          radial(p - x.axis_point, x.axis_dir, rho, h);
          return rho - x.radius;
        } else if constexpr (std::is_same_v<T, Cone>) {
          radial(p - x.apex, x.axis_dir, rho, h);
          return rho * std::cos(x.half_angle) - h * std::sin(x.half_angle);
        } else if constexpr (std::is_same_v<T, Torus>) {
          radial(p - x.center, x.axis_dir, rho, h);
          return std::sqrt((rho - x.major_radius) * (rho - x.major_radius) + h * h) -
                 x.minor_radius;
        } else {
          const Eigen::Vector2d f = foot_parameters(x, p);
          const BSplineJet j = evaluate(x, f[0], f[1]);
          const Eigen::Vector3d d = p - j.point;
          return d.dot(j.du.cross(j.dv)) >= 0 ? d.norm() : -d.norm();
        }
      },
      s);
}

Eigen::Vector3d surface_normal(const Surface& s, const Eigen::Vector3d& p) {
  return std::visit(
      [&p](const auto& x) -> Eigen::Vector3d {
        using T = std::decay_t<decltype(x)>;
        double rho, h;
        if constexpr (std::is_same_v<T, Plane>) {
          return x.normal;
        } else if constexpr (std::is_same_v<T, Sphere>) {
          const Eigen::Vector3d d = p - x.center;
          return d.norm() > 0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitZ();
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          return radial(p - x.axis_point, x.axis_dir, rho, h);
        } else if constexpr (std::is_same_v<T, Cone>) {
          const Eigen::Vector3d n = radial(p - x.apex, x.axis_dir, rho, h);
          return std::cos(x.half_angle) * n - std::sin(x.half_angle) * x.axis_dir;
        } else if constexpr (std::is_same_v<T, Torus>) {
          const Eigen::Vector3d n = radial(p - x.center, x.axis_dir, rho, h);
          const Eigen::Vector3d d = (rho - x.major_radius) * n + h * x.axis_dir;
          return d.norm() > 0 ? Eigen::Vector3d(d.normalized()) : n;
        } else {
          const Eigen::Vector2d f = foot_parameters(x, p);
          return normal_at(x, f[0], f[1]);
        }
      },
      s);
}

Surface canonical(const Surface& s, std::span<const Eigen::Vector3d> points) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p;
  if (!points.empty()) c /= double(points.size());
  auto sign = [](const Eigen::Vector3d& a) {
    int k;
    a.cwiseAbs().maxCoeff(&k);
    return a[k] < 0 ? Eigen::Vector3d(-a) : a;
  };
  Surface out = s;
  if (auto* p = std::get_if<Plane>(&out)) {
    p->normal = sign(p->normal);
    p->point = c - p->normal.dot(c - p->point) * p->normal;
  } else if (auto* cy = std::get_if<Cylinder>(&out)) {
    cy->axis_dir = sign(cy->axis_dir);
    cy->axis_point += (c - cy->axis_point).dot(cy->axis_dir) * cy->axis_dir;
  } else if (auto* t = std::get_if<Torus>(&out)) {
    t->axis_dir = sign(t->axis_dir);
  }
  return out;
}

Eigen::Vector3d project(const Surface& s, const Eigen::Vector3d& p) {
  if (const auto* b = std::get_if<BSpline>(&s)) {
    const Eigen::Vector2d f = foot_parameters(*b, p);
    return evaluate(*b, f[0], f[1]).point;
  }
  return p - signed_distance(s, p) * surface_normal(s, p);
}

}  // namespace c2c
