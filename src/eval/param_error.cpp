#include "c2c/eval/param_error.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "c2c/fit/bspline.h"

namespace c2c::eval {

double axis_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, bool oriented) {
  const double c = std::clamp(oriented ? a.dot(b) : std::abs(a.dot(b)), -1.0, 1.0);
  // atan2 of the cross-product keeps precision for tiny angles.
  return std::atan2(a.cross(b).norm(), c);
}

ParamError compare_surfaces(const Surface& fit, const Surface& truth, double size) {
  ParamError e;
  if (fit.index() != truth.index()) return e;
  e.same_kind = true;
  std::visit(
      [&](const auto& t) {
        using T = std::decay_t<decltype(t)>;
        const T& f = std::get<T>(fit);
        if constexpr (std::is_same_v<T, Plane>) {
          e.angle = axis_angle(f.normal, t.normal, false);
          e.position = std::abs(t.normal.dot(f.point - t.point)) / size;
        } else if constexpr (std::is_same_v<T, Sphere>) {
          e.position = (f.center - t.center).norm() / size;
          e.radius = std::abs(f.radius - t.radius) / t.radius;
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          e.angle = axis_angle(f.axis_dir, t.axis_dir, false);
          const Eigen::Vector3d w = f.axis_point - t.axis_point;
          e.position = (w - w.dot(t.axis_dir) * t.axis_dir).norm() / size;
          e.radius = std::abs(f.radius - t.radius) / t.radius;
        } else if constexpr (std::is_same_v<T, Cone>) {
          e.angle = axis_angle(f.axis_dir, t.axis_dir, true);
          e.position = (f.apex - t.apex).norm() / size;
          e.radius = std::abs(f.half_angle - t.half_angle);
        } else if constexpr (std::is_same_v<T, Torus>) {
          e.angle = axis_angle(f.axis_dir, t.axis_dir, false);
          e.position = (f.center - t.center).norm() / size;
          e.radius = std::max(std::abs(f.major_radius - t.major_radius) / t.major_radius,
                              std::abs(f.minor_radius - t.minor_radius) / t.minor_radius);
        } else {  // the largest distance of the fit from the truth, over an 11 x 11 grid of it
          const double u0 = t.knots_u(0), u1 = t.knots_u(t.knots_u.size() - 1);
          const double v0 = t.knots_v(0), v1 = t.knots_v(t.knots_v.size() - 1);
          for (int i = 0; i <= 10; ++i)
            for (int j = 0; j <= 10; ++j) {
              const Eigen::Vector3d p =
                  evaluate(t, u0 + (u1 - u0) * i / 10, v0 + (v1 - v0) * j / 10).point;
              e.position = std::max(e.position, std::abs(signed_distance(f, p)) / size);
            }
        }
      },
      truth);
  return e;
}

}  // namespace c2c::eval
