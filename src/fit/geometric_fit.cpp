#include "c2c/fit/geometric_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

#include "c2c/core/error.h"

namespace c2c {

namespace {

using Vec3 = Eigen::Vector3d;

// Residual and Jacobian row of one point (row() below). Charts (delta = local parameters):
//  plane    : normal += d0 u + d1 v (about `point`), point += d2 n
//  sphere   : center += (d0, d1, d2), radius += d3
//  cylinder : axis += d0 u + d1 v (about axis_point), axis_point += d2 u + d3 v, radius += d4
//  cone     : axis += d0 u + d1 v (about apex), apex += (d2, d3, d4), half_angle += d5
//  torus    : axis += d0 u + d1 v (about center), center += (d2, d3, d4), R += d5, r += d6
void axial(const Vec3& w, const Vec3& a, double& rho, double& h, Vec3& n) {
  h = w.dot(a);
  const Vec3 q = w - h * a;
  rho = q.norm();
  n = rho > 0 ? Vec3(q / rho) : a.unitOrthogonal();
}

// What the rows of one surface share: the frame about its normal or axis, and a cone's
// cosine and sine, computed once per surface instead of once per point.
struct Frame {
  Vec3 u, v;
  double ca = 1, sa = 0;
};

Frame frame_of(const Surface& s) {
  Frame c;
  std::visit(
      [&c](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Plane>) {
          orthonormal_frame(x.normal, c.u, c.v);
        } else if constexpr (!std::is_same_v<T, Sphere> && !std::is_same_v<T, BSpline>) {
          orthonormal_frame(x.axis_dir, c.u, c.v);
          if constexpr (std::is_same_v<T, Cone>) {
            c.ca = std::cos(x.half_angle);
            c.sa = std::sin(x.half_angle);
          }
        }
      },
      s);
  return c;
}

// signed_distance(s, p), with the frame of s.
double distance(const Surface& s, const Frame& c, const Vec3& p) {
  if (const auto* x = std::get_if<Cone>(&s)) {
    double rho, h;
    Vec3 n;
    axial(p - x->apex, x->axis_dir, rho, h, n);
    return rho * c.ca - h * c.sa;
  }
  return signed_distance(s, p);
}

double row(const Surface& s, const Frame& c, const Vec3& p, double* j) {
  const Vec3& u = c.u;
  const Vec3& v = c.v;
  return std::visit(
      [&](const auto& x) -> double {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Plane>) {
          const Vec3 w = p - x.point;
          j[0] = u.dot(w);
          j[1] = v.dot(w);
          j[2] = -1;
          return x.normal.dot(w);
        } else if constexpr (std::is_same_v<T, Sphere>) {
          const Vec3 w = p - x.center;
          const double len = w.norm();
          const Vec3 n = len > 0 ? Vec3(w / len) : Vec3::UnitZ();
          j[0] = -n.x();
          j[1] = -n.y();
          j[2] = -n.z();
          j[3] = -1;
          return len - x.radius;
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          Vec3 n;
          double rho, h;
          axial(p - x.axis_point, x.axis_dir, rho, h, n);
          j[0] = -h * n.dot(u);
          j[1] = -h * n.dot(v);
          j[2] = -n.dot(u);
          j[3] = -n.dot(v);
          j[4] = -1;
          return rho - x.radius;
        } else if constexpr (std::is_same_v<T, Cone>) {
          Vec3 n;
          double rho, h;
          axial(p - x.apex, x.axis_dir, rho, h, n);
          const double ca = c.ca, sa = c.sa;
          const double k = -(h * ca + rho * sa);
          j[0] = k * n.dot(u);
          j[1] = k * n.dot(v);
          const Vec3 dc = -ca * n + sa * x.axis_dir;
          j[2] = dc.x();
          j[3] = dc.y();
          j[4] = dc.z();
          j[5] = -rho * sa - h * ca;
          return rho * ca - h * sa;
        } else if constexpr (std::is_same_v<T, Torus>) {
          Vec3 n;
          double rho, h;
          axial(p - x.center, x.axis_dir, rho, h, n);
          const double dr = rho - x.major_radius;
          // (std::hypot guards a range we never reach, slowly)
          double s2 = std::sqrt(dr * dr + h * h);
          if (s2 == 0) s2 = 1e-300;
          const double k = h * x.major_radius / s2;
          j[0] = k * n.dot(u);
          j[1] = k * n.dot(v);
          const Vec3 dc = -(dr * n + h * x.axis_dir) / s2;
          j[2] = dc.x();
          j[3] = dc.y();
          j[4] = dc.z();
          j[5] = -dr / s2;
          j[6] = -1;
          return s2 - x.minor_radius;
        } else {  // B-splines are not refined here (refine_geometric refuses them)
          return signed_distance(s, p);
        }
      },
      s);
}

Vec3 rotate_axis(const Vec3& a, double d0, double d1) {
  Vec3 u, v;
  orthonormal_frame(a, u, v);
  return (a + d0 * u + d1 * v).normalized();
}

Surface retract(const Surface& s, const Eigen::VectorXd& d) {
  return std::visit(
      [&d](const auto& x) -> Surface {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Plane>) {
          const Vec3 n = rotate_axis(x.normal, d[0], d[1]);
          return Plane{x.point + d[2] * n, n};
        } else if constexpr (std::is_same_v<T, Sphere>) {
          return Sphere{x.center + d.head<3>(), x.radius + d[3]};
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          Vec3 u, v;
          orthonormal_frame(x.axis_dir, u, v);
          return Cylinder{x.axis_point + d[2] * u + d[3] * v, rotate_axis(x.axis_dir, d[0], d[1]),
                          x.radius + d[4]};
        } else if constexpr (std::is_same_v<T, Cone>) {
          return Cone{x.apex + d.segment<3>(2), rotate_axis(x.axis_dir, d[0], d[1]),
                      x.half_angle + d[5]};
        } else if constexpr (std::is_same_v<T, Torus>) {
          return Torus{x.center + d.segment<3>(2), rotate_axis(x.axis_dir, d[0], d[1]),
                       x.major_radius + d[5], x.minor_radius + d[6]};
        } else {
          return x;
        }
      },
      s);
}

bool in_range(const Surface& s, double extent) {
  return std::visit(
      [extent](const auto& x) -> bool {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Plane>) {
          return x.normal.allFinite() && x.point.allFinite();
        } else if constexpr (std::is_same_v<T, Sphere>) {
          return x.center.allFinite() && x.radius > 0 && x.radius < 1e4 * extent;
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          return x.axis_point.allFinite() && x.radius > 0 && x.radius < 1e4 * extent;
        } else if constexpr (std::is_same_v<T, Cone>) {
          return x.apex.allFinite() && x.half_angle > 1e-4 && x.half_angle < M_PI / 2 - 1e-4;
        } else if constexpr (std::is_same_v<T, Torus>) {
          return x.center.allFinite() && x.minor_radius > 0 && x.major_radius > 0 &&
                 x.major_radius < 1e4 * extent;
        } else {
          return x.heights.allFinite();
        }
      },
      s);
}

// Standard errors of the CAD parameters from the chart covariance.
std::vector<std::pair<std::string, double>> std_errors(SurfaceKind kind,
                                                       const Eigen::MatrixXd& cov) {
  auto sd = [&cov](int i) { return std::sqrt(std::max(cov(i, i), 0.0)); };
  auto pair_sd = [&cov](int i) { return std::sqrt(std::max(cov(i, i) + cov(i + 1, i + 1), 0.0)); };
  auto triple_sd = [&cov](int i) {
    return std::sqrt(std::max(cov(i, i) + cov(i + 1, i + 1) + cov(i + 2, i + 2), 0.0));
  };
  switch (kind) {
    case SurfaceKind::kPlane:
      return {{"normal", pair_sd(0)}, {"offset", sd(2)}};
    case SurfaceKind::kSphere:
      return {{"center", triple_sd(0)}, {"radius", sd(3)}};
    case SurfaceKind::kCylinder:
      return {{"axis_dir", pair_sd(0)}, {"axis_point", pair_sd(2)}, {"radius", sd(4)}};
    case SurfaceKind::kCone:
      return {{"axis_dir", pair_sd(0)}, {"apex", triple_sd(2)}, {"half_angle", sd(5)}};
    case SurfaceKind::kTorus:
      return {{"axis_dir", pair_sd(0)},
              {"center", triple_sd(2)},
              {"major_radius", sd(5)},
              {"minor_radius", sd(6)}};
    case SurfaceKind::kBSpline:
      return {};
  }
  return {};
}

}  // namespace

Eigen::MatrixXd residual_jacobian(const Surface& s, std::span<const Eigen::Vector3d> points) {
  if (kind_of(s) == SurfaceKind::kBSpline)
    throw Error(ErrorCode::kInternal, "residual_jacobian: a B-spline has no chart here");
  const int m = parameter_count(kind_of(s));
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> j(points.size(), m);
  const Frame c = frame_of(s);
  for (std::size_t i = 0; i < points.size(); ++i) row(s, c, points[i], j.row(i).data());
  return j;
}

std::vector<std::pair<std::string, double>> standard_errors(
    const FitResult& r, std::span<const Eigen::Vector3d> points) {
  const SurfaceKind kind = kind_of(r.surface);
  const int m = parameter_count(kind);
  const std::size_t n = points.size();
  if (kind == SurfaceKind::kBSpline || n <= static_cast<std::size_t>(m)) return {};
  const Eigen::MatrixXd jac = residual_jacobian(r.surface, points);
  Eigen::LDLT<Eigen::MatrixXd> ldlt(jac.transpose() * jac);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) return {};
  const double sigma2 = r.rms * r.rms * double(n) / double(n - m);
  return std_errors(kind, sigma2 * ldlt.solve(Eigen::MatrixXd::Identity(m, m)));
}

std::optional<FitResult> refine_geometric(const Surface& initial,
                                          std::span<const Eigen::Vector3d> points,
                                          const GeometricFitOptions& options) {
  const SurfaceKind kind = kind_of(initial);
  const int m = parameter_count(kind);
  const std::size_t n = points.size();
  if (kind == SurfaceKind::kBSpline || n < static_cast<std::size_t>(m)) return std::nullopt;
  Vec3 lo = points[0], hi = points[0];
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = std::max((hi - lo).norm(), 1e-300);

  auto weight = [&options](double r) {
    if (!options.huber_scale) return 1.0;
    const double k = *options.huber_scale, a = std::abs(r);
    return a <= k ? 1.0 : k / a;
  };
  auto loss = [&options](double r) {
    if (!options.huber_scale) return r * r;
    const double k = *options.huber_scale, a = std::abs(r);
    return a <= k ? r * r : 2 * k * a - k * k;
  };
  auto cost_of = [&](const Surface& s) {
    const Frame frame = frame_of(s);
    double c = 0;
    for (const auto& p : points) c += loss(distance(s, frame, p));
    return c;
  };

  Surface x = initial;
  if (!in_range(x, extent)) return std::nullopt;
  double cost = cost_of(x);
  double lambda = -1;
  int it = 0;
  int creeping = 0;  // consecutive steps that gained under 1e-6 of the cost
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jac(n, m);
  Eigen::VectorXd res(n), sw(n);
  for (; it < options.max_iterations; ++it) {
    // Weighted normal equations H = J^T W J, g = J^T W r in one product each.
    const Frame frame = frame_of(x);
    for (std::size_t i = 0; i < n; ++i) {
      res[i] = row(x, frame, points[i], jac.row(i).data());
      sw[i] = std::sqrt(weight(res[i]));
    }
    jac.array().colwise() *= sw.array();
    const Eigen::MatrixXd h = jac.transpose() * jac;
    const Eigen::VectorXd g = jac.transpose() * sw.cwiseProduct(res);
    const Eigen::VectorXd diag = h.diagonal().cwiseMax(1e-300);
    if (lambda < 0) lambda = 1e-6;
    bool improved = false;
    Eigen::VectorXd step;
    while (lambda < 1e12) {
      Eigen::MatrixXd a = h;
      a.diagonal() += lambda * diag;
      step = a.ldlt().solve(-g);
      const Surface candidate = retract(x, step);
      if (!in_range(candidate, extent)) {
        lambda *= 10;
        continue;
      }
      const double c = cost_of(candidate);
      if (c < cost) {
        x = candidate;
        improved = true;
        const double gain = (cost - c) / std::max(cost, 1e-300);
        cost = c;
        lambda = std::max(lambda / 10, 1e-12);
        // Converged when a step gains under 1e-10 of the cost (near the minimum, where the
        // gains fall quadratically, the next would gain far less). A fit that creeps toward a
        // limit it never reaches (a sphere opening into the plane it is fitted to, a torus into
        // a cylinder) gains a little at every step for hundreds of steps: after five steps under
        // 1e-6 each it stops too; a hundred more steps gaining as little would lower the cost by
        // about 1e-4 of itself, small against the kind choice's penalty of log(n) per parameter.
        creeping = gain < 1e-6 ? creeping + 1 : 0;
        if (gain < 1e-10 || creeping >= 5) it = options.max_iterations;
        break;
      }
      lambda *= 10;
    }
    // Converged when no step lowers the cost, or the scaled step is negligible.
    if (!improved) break;
    if ((step.array() * diag.array().sqrt()).matrix().norm() <
        1e-13 * std::sqrt(std::max(cost, 1e-300) + 1e-300 * n))
      break;
  }
  // Apexes and centres that ran away mean the data is another kind.
  if (const auto* cone = std::get_if<Cone>(&x); cone && (cone->apex - lo).norm() > 1e3 * extent)
    return std::nullopt;

  FitResult result = make_result(canonical(x, points), points);
  result.iterations = it;
  result.std_errors = standard_errors(result, points);
  return result;
}

}  // namespace c2c
