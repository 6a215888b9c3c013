#include "c2c/synth/sample_surface.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "c2c/core/draws.h"
#include "c2c/fit/bspline.h"

namespace c2c::synth {

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0, 1);
  const std::array<double, 4> q = draws<4>(g, rng);
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

Surface random_surface(SurfaceKind kind, double scale, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const double two_pi = 2 * std::numbers::pi;
  const Eigen::Matrix3d rot = random_rotation(rng);
  const Eigen::Vector3d t = scale * (draw_vector(u, rng) - Eigen::Vector3d::Constant(0.5)) * 4;
  const Eigen::Vector3d axis = rot.col(2);
  switch (kind) {
    case SurfaceKind::kPlane:
      return Plane{t, axis};
    case SurfaceKind::kSphere:
      return Sphere{t, scale * (0.5 + u(rng))};
    case SurfaceKind::kCylinder:
      return Cylinder{t, axis, scale * (0.5 + u(rng))};
    case SurfaceKind::kCone:
      return Cone{t, axis, (10 + 50 * u(rng)) * std::numbers::pi / 180};
    case SurfaceKind::kTorus: {
      const double minor = scale * (0.2 + 0.2 * u(rng));
      return Torus{t, axis, minor * (2 + 2 * u(rng)), minor};
    }
    case SurfaceKind::kBSpline: {
      // Swells of one to two and a half waves across, up to a quarter of the side high.
      BSpline b{t,
                rot.col(0),
                rot.col(1),
                uniform_knots(-scale, scale, 4),
                uniform_knots(-scale, scale, 4),
                Eigen::MatrixXd(7, 7)};
      const double wu = (1 + 1.5 * u(rng)) / scale, wv = (1 + 1.5 * u(rng)) / scale;
      const double pu = two_pi * u(rng), pv = two_pi * u(rng);
      const BSpline::Knots gu = greville(b.knots_u), gv = greville(b.knots_v);
      for (int i = 0; i < 7; ++i)
        for (int j = 0; j < 7; ++j)
          b.heights(i, j) = 0.25 * scale * std::sin(wu * gu(i) + pu) * std::cos(wv * gv(j) + pv);
      return b;
    }
  }
  return Plane{t, axis};
}

Sample sample_surface(const Surface& s, double coverage, int n, double sigma, std::mt19937_64& rng,
                      double scale) {
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  Sample out;
  auto frame = [](const Eigen::Vector3d& a, Eigen::Vector3d& e1, Eigen::Vector3d& e2) {
    orthonormal_frame(a, e1, e2);
  };
  const double two_pi = 2 * std::numbers::pi;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p;
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          Eigen::Vector3d e1, e2;
          if constexpr (std::is_same_v<T, Plane>) {
            frame(x.normal, e1, e2);
            const double side = 2 * scale;
            const std::array<double, 2> c = draws<2>(u, rng);
            p = x.point + side * coverage * ((c[0] - 0.5) * e1 + (c[1] - 0.5) * e2);
            out.size = side;
          } else if constexpr (std::is_same_v<T, Sphere>) {
            Eigen::Vector3d d;
            do d = draw_vector(g, rng).normalized();
            while ((1 - d.z()) / 2 > coverage);
            const Eigen::Matrix3d r =
                Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(),
                                                   Eigen::Vector3d(1, 2, 3).normalized())
                    .toRotationMatrix();
            p = x.center + x.radius * r * d;
            out.size = 2 * x.radius;
          } else if constexpr (std::is_same_v<T, Cylinder>) {
            frame(x.axis_dir, e1, e2);
            const double a = two_pi * coverage * u(rng), h = 2 * x.radius * (u(rng) - 0.5) * 2;
            p = x.axis_point + h * x.axis_dir + x.radius * (std::cos(a) * e1 + std::sin(a) * e2);
            out.size = 4 * x.radius;
          } else if constexpr (std::is_same_v<T, Cone>) {
            frame(x.axis_dir, e1, e2);
            const double t0 = scale, t1 = 2.5 * scale;  // a band of the nappe, away from the apex
            const double a = two_pi * coverage * u(rng);
            double t;
            do t = t0 + (t1 - t0) * u(rng);
            while (u(rng) * t1 > t);  // area-uniform: density grows with t
            const double r = t * std::tan(x.half_angle);
            p = x.apex + t * x.axis_dir + r * (std::cos(a) * e1 + std::sin(a) * e2);
            out.size = std::hypot(t1 - t0, (t1 - t0) * std::tan(x.half_angle)) +
                       2 * t1 * std::tan(x.half_angle);
          } else if constexpr (std::is_same_v<T, BSpline>) {
            const double u0 = x.knots_u(0), u1 = x.knots_u(x.knots_u.size() - 1);
            const double v0 = x.knots_v(0), v1 = x.knots_v(x.knots_v.size() - 1);
            const std::array<double, 2> c = draws<2>(u, rng);
            p = evaluate(x, u0 + coverage * (u1 - u0) * c[0], v0 + (v1 - v0) * c[1]).point;
            out.size = std::max(u1 - u0, v1 - v0);
          } else {
            frame(x.axis_dir, e1, e2);
            double a, b;
            do {
              a = two_pi * coverage * u(rng);
              b = two_pi * u(rng);
            } while (u(rng) * (x.major_radius + x.minor_radius) >
                     x.major_radius + x.minor_radius * std::cos(b));
            const Eigen::Vector3d radial = std::cos(a) * e1 + std::sin(a) * e2;
            p = x.center + (x.major_radius + x.minor_radius * std::cos(b)) * radial +
                x.minor_radius * std::sin(b) * x.axis_dir;
            out.size = 2 * (x.major_radius + x.minor_radius);
          }
        },
        s);
    const Eigen::Vector3d nrm = surface_normal(s, p);
    out.normals.push_back(nrm);
    out.points.push_back(p + sigma * g(rng) * nrm);
  }
  return out;
}

double surface_size(const Surface& s, double scale) {
  std::mt19937_64 rng(0);
  return sample_surface(s, 1.0, 1, 0.0, rng, scale).size;
}

}  // namespace c2c::synth
