#include "c2c/fit/fit_primitives.h"

#include <tbb/parallel_for.h>

#include <Eigen/Dense>
#include <cmath>

#include "c2c/fit/quadric.h"

namespace c2c {

namespace {

using Vec3 = Eigen::Vector3d;

Vec3 centroid(std::span<const Vec3> pts) {
  Vec3 c = Vec3::Zero();
  for (const auto& p : pts) c += p;
  return c / double(pts.size());
}

double rms_radius(std::span<const Vec3> pts, const Vec3& c) {
  double s = 0;
  for (const auto& p : pts) s += (p - c).squaredNorm();
  return std::sqrt(s / double(pts.size()));
}

// Kasa circle fit in 2D: centre and radius minimising sum (|p - c|^2 - r^2)^2, in coordinates
// centred and scaled for conditioning.
std::optional<std::pair<Eigen::Vector2d, double>> fit_circle(
    const std::vector<Eigen::Vector2d>& p) {
  if (p.size() < 3) return std::nullopt;
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (const auto& x : p) m += x;
  m /= double(p.size());
  double s = 0;
  for (const auto& x : p) s += (x - m).squaredNorm();
  s = std::sqrt(s / double(p.size()));
  if (!(s > 0)) return std::nullopt;
  Eigen::MatrixXd a(p.size(), 3);
  Eigen::VectorXd b(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d x = (p[i] - m) / s;
    a.row(i) << 2 * x.x(), 2 * x.y(), 1;
    b[i] = x.squaredNorm();
  }
  const Eigen::Vector3d k = a.colPivHouseholderQr().solve(b);
  const double r2 = k[2] + k.head<2>().squaredNorm();
  if (!(r2 > 0) || !k.allFinite()) return std::nullopt;
  return std::make_pair(Eigen::Vector2d(m + s * k.head<2>()), s * std::sqrt(r2));
}

// Smallest eigenvector of sum (n - mean)(n - mean)^T (centred = true) or of sum n n^T.
Vec3 normal_direction(std::span<const Vec3> normals, bool centred) {
  Vec3 mean = Vec3::Zero();
  if (centred) mean = centroid(normals);
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const auto& n : normals) c.noalias() += (n - mean) * (n - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c);
  return es.eigenvectors().col(0);
}

Cylinder cylinder_from_axis(std::span<const Vec3> pts, const Vec3& axis, bool& ok) {
  Vec3 u, v;
  orthonormal_frame(axis, u, v);
  const Vec3 c = centroid(pts);
  std::vector<Eigen::Vector2d> proj(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) proj[i] = {u.dot(pts[i] - c), v.dot(pts[i] - c)};
  const auto circle = fit_circle(proj);
  ok = circle.has_value();
  if (!ok) return {};
  return Cylinder{c + circle->first.x() * u + circle->first.y() * v, axis, circle->second};
}

// The best of several starts: each refined with a short budget, the best then to convergence
// (a start that crawls toward another kind, such as a torus opening into a cylinder, costs little).
std::optional<FitResult> best_of(const std::vector<Surface>& starts, std::span<const Vec3> pts,
                                 const GeometricFitOptions& options) {
  if (starts.size() == 1) return refine_geometric(starts.front(), pts, options);
  GeometricFitOptions probe = options;
  probe.max_iterations = std::min(options.max_iterations, 25);
  // The probes are independent: refined in parallel, the first of the lowest rms wins.
  std::vector<std::optional<FitResult>> probes(starts.size());
  tbb::parallel_for(std::size_t{0}, starts.size(),
                    [&](std::size_t k) { probes[k] = refine_geometric(starts[k], pts, probe); });
  std::optional<FitResult> best;
  for (auto& r : probes)
    if (r && (!best || r->rms < best->rms)) best = std::move(r);
  if (!best) return best;
  auto final = refine_geometric(best->surface, pts, options);
  return final ? final : best;
}

std::vector<Surface> quadric_starts(std::span<const Vec3> pts, SurfaceKind kind) {
  std::vector<Surface> out;
  if (const auto q = fit_quadric_taubin(pts))
    for (const Surface& s : quadric_surfaces(*q, pts))
      if (kind_of(s) == kind) out.push_back(s);
  return out;
}

}  // namespace

std::optional<FitResult> fit_plane(std::span<const Vec3> points) {
  if (points.size() < 3) return std::nullopt;
  const Vec3 c = centroid(points);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov.noalias() += (p - c) * (p - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  if (es.info() != Eigen::Success || !(es.eigenvalues()[1] > 1e-12 * es.eigenvalues()[2]))
    return std::nullopt;  // collinear (or a single point)
  FitResult r = make_result(canonical(Plane{c, es.eigenvectors().col(0)}, points), points);
  r.std_errors = standard_errors(r, points);
  return r;
}

std::optional<FitResult> fit_sphere(const FitInput& in, const GeometricFitOptions& options) {
  const auto pts = in.points;
  if (pts.size() < 4) return std::nullopt;
  // Algebraic start: |p|^2 + D.p + E = 0, in centred and scaled coordinates.
  const Vec3 c = centroid(pts);
  const double s = rms_radius(pts, c);
  if (!(s > 0)) return std::nullopt;
  Eigen::MatrixXd a(pts.size(), 4);
  Eigen::VectorXd b(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec3 x = (pts[i] - c) / s;
    a.row(i) << 2 * x.x(), 2 * x.y(), 2 * x.z(), 1;
    b[i] = x.squaredNorm();
  }
  const Eigen::Vector4d k = a.colPivHouseholderQr().solve(b);
  const double r2 = k[3] + k.head<3>().squaredNorm();
  if (!(r2 > 0) || !k.allFinite()) return std::nullopt;
  return refine_geometric(Sphere{c + s * k.head<3>(), s * std::sqrt(r2)}, pts, options);
}

std::optional<FitResult> fit_cylinder(const FitInput& in, const GeometricFitOptions& options) {
  const auto pts = in.points;
  if (pts.size() < 5) return std::nullopt;
  std::vector<Surface> starts;
  if (!in.normals.empty()) {
    bool ok = false;
    const Cylinder c = cylinder_from_axis(pts, normal_direction(in.normals, false), ok);
    if (ok) starts.push_back(c);
  }
  for (const Surface& q : quadric_starts(pts, SurfaceKind::kCylinder)) {
    bool ok = false;  // keep the quadric's axis, re-fit the circle on it
    const Cylinder c = cylinder_from_axis(pts, std::get<Cylinder>(q).axis_dir, ok);
    if (ok) starts.push_back(c);
  }
  return best_of(starts, pts, options);
}

std::optional<FitResult> fit_cone(const FitInput& in, const GeometricFitOptions& options,
                                  const std::vector<Surface>& extra_starts) {
  const auto pts = in.points;
  if (pts.size() < 6) return std::nullopt;
  std::vector<Surface> starts = extra_starts;
  if (!in.normals.empty()) {
    // The normals make a constant angle with the axis; every tangent plane contains the apex.
    Vec3 axis = normal_direction(in.normals, true);
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    Vec3 rhs = Vec3::Zero();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Matrix3d nn = in.normals[i] * in.normals[i].transpose();
      m += nn;
      rhs += nn * pts[i];
    }
    const Vec3 apex = m.ldlt().solve(rhs);
    if (apex.allFinite()) {
      double side = 0, angle = 0;
      for (const auto& p : pts) side += (p - apex).dot(axis);
      if (side < 0) axis = -axis;
      for (const auto& p : pts) {
        const Vec3 w = p - apex;
        const double h = w.dot(axis);
        angle += std::atan2((w - h * axis).norm(), h);
      }
      angle /= double(pts.size());
      if (angle > 1e-3 && angle < M_PI / 2 - 1e-3) starts.push_back(Cone{apex, axis, angle});
    }
  }
  for (const Surface& q : quadric_starts(pts, SurfaceKind::kCone)) starts.push_back(q);
  return best_of(starts, pts, options);
}

std::optional<FitResult> fit_torus(const FitInput& in, const GeometricFitOptions& options,
                                   const std::vector<Surface>& extra_starts) {
  const auto pts = in.points;
  if (pts.size() < 7) return std::nullopt;
  std::vector<Surface> starts = extra_starts;
  if (in.normals.size() != pts.size()) return best_of(starts, pts, options);
  // Every normal line lies in a meridian plane, so it meets the axis. With Pluecker coordinates
  // (d, m) for the axis and (n_i, p_i x n_i) for the normal lines, meeting means
  // d . (p_i x n_i) + m . n_i = 0: the axis is the smallest eigenvector of the 6x6 moment matrix.
  const Vec3 c0 = centroid(pts);
  const double s = rms_radius(pts, c0);
  if (!(s > 0)) return std::nullopt;
  Eigen::Matrix<double, 6, 6> mm = Eigen::Matrix<double, 6, 6>::Zero();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec3 p = (pts[i] - c0) / s;
    Eigen::Matrix<double, 6, 1> l;
    l << p.cross(in.normals[i]), in.normals[i];
    mm.noalias() += l * l.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(mm);
  const Eigen::Matrix<double, 6, 1> line = es.eigenvectors().col(0);
  Vec3 d = line.head<3>();
  const Vec3 m = line.tail<3>();
  if (!(d.norm() > 1e-9)) return best_of(starts, pts, options);
  const Vec3 foot = c0 + s * d.cross(m) / d.squaredNorm();  // axis point nearest the centroid
  d.normalize();
  // In the meridian half-plane (rho, h) the points lie on the tube circle.
  std::vector<Eigen::Vector2d> mer(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec3 w = pts[i] - foot;
    const double h = w.dot(d);
    mer[i] = {(w - h * d).norm(), h};
  }
  const auto circle = fit_circle(mer);
  if (circle && circle->first.x() > 0)
    starts.push_back(Torus{foot + circle->first.y() * d, d, circle->first.x(), circle->second});
  return best_of(starts, pts, options);
}

std::vector<Surface> nested_starts(const Cylinder& c, SurfaceKind target,
                                   std::span<const Vec3> points) {
  std::vector<Surface> out;
  const Vec3 foot = c.axis_point + (centroid(points) - c.axis_point).dot(c.axis_dir) * c.axis_dir;
  if (target == SurfaceKind::kCone) {
    const double half = 2.0 * M_PI / 180;
    for (double sign : {1.0, -1.0}) {
      const Vec3 a = sign * c.axis_dir;
      out.push_back(Cone{foot - a * (c.radius / std::tan(half)), a, half});
    }
  } else if (target == SurfaceKind::kTorus) {
    Vec3 u, v;
    orthonormal_frame(c.axis_dir, u, v);
    const double major = 20 * c.radius;
    for (const Vec3& d : {u, Vec3(-u), v, Vec3(-v)})
      out.push_back(Torus{foot + major * d, c.axis_dir.cross(d), major, c.radius});
  }
  return out;
}

std::optional<FitResult> fit_kind(SurfaceKind kind, const FitInput& in,
                                  const GeometricFitOptions& options,
                                  const std::vector<Surface>& extra_starts) {
  switch (kind) {
    case SurfaceKind::kPlane: {
      if (!options.huber_scale) return fit_plane(in.points);
      auto start = fit_plane(in.points);
      return start ? refine_geometric(start->surface, in.points, options) : start;
    }
    case SurfaceKind::kSphere:
      return fit_sphere(in, options);
    case SurfaceKind::kCylinder:
      return fit_cylinder(in, options);
    case SurfaceKind::kCone:
      return fit_cone(in, options, extra_starts);
    case SurfaceKind::kTorus:
      return fit_torus(in, options, extra_starts);
  }
  return std::nullopt;
}

}  // namespace c2c
