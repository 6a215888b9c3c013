#include "c2c/fit/quadric.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>

namespace c2c {

namespace {

using Vec3 = Eigen::Vector3d;
using Vec10 = Eigen::Matrix<double, 10, 1>;

// Centring and scaling to unit rms radius: x' = (x - mean) / scale.
struct Normalisation {
  Vec3 mean = Vec3::Zero();
  double scale = 1;
};

Normalisation normalisation(std::span<const Vec3> pts) {
  Normalisation t;
  for (const auto& p : pts) t.mean += p;
  t.mean /= double(pts.size());
  double s = 0;
  for (const auto& p : pts) s += (p - t.mean).squaredNorm();
  t.scale = std::sqrt(s / double(pts.size()));
  if (!(t.scale > 0)) t.scale = 1;
  return t;
}

// Simple-basis coefficients (x^2, y^2, z^2, 2yz, 2xz, 2xy, 2x, 2y, 2z, 1) -> Quadric.
Quadric from_simple(const Vec10& c) {
  Quadric q;
  q.a << c[0], c[5], c[4], c[5], c[1], c[3], c[4], c[3], c[2];
  q.b = Vec3(c[6], c[7], c[8]);
  q.d = c[9];
  return q;
}

Eigen::Matrix<double, 1, 10> simple_row(const Vec3& p) {
  const double x = p.x(), y = p.y(), z = p.z();
  Eigen::Matrix<double, 1, 10> r;
  r << x * x, y * y, z * z, 2 * y * z, 2 * x * z, 2 * x * y, 2 * x, 2 * y, 2 * z, 1;
  return r;
}

// The quadric in original coordinates from the one in normalised coordinates.
Quadric denormalise(const Quadric& n, const Normalisation& t) {
  // Q(x) = Qn((x - m) / s): A = An / s^2, b = (bn - An m / s) / s, d = Qn(-m / s).
  Quadric q;
  q.a = n.a / (t.scale * t.scale);
  q.b = (n.b - n.a * t.mean / t.scale) / t.scale;
  q.d = n.value(-t.mean / t.scale);
  return q;
}

double summed_distance(const Quadric& q, std::span<const Vec3> pts) {
  double s = 0;
  for (const auto& p : pts) s += q.approx_distance(p);
  return s;
}

}  // namespace

double Quadric::approx_distance(const Vec3& x) const {
  const double g = gradient(x).norm();
  const double v = std::abs(value(x));
  return g > 0 ? v / g : (v > 0 ? std::numeric_limits<double>::infinity() : 0.0);
}

std::optional<Quadric> fit_quadric_seed(std::span<const Vec3> points, QuadricBasis basis) {
  const std::size_t n = points.size();
  if (n < 9) return std::nullopt;
  const Normalisation t = normalisation(points);
  std::vector<Vec3> np(n);
  for (std::size_t i = 0; i < n; ++i) np[i] = (points[i] - t.mean) / t.scale;
  // Columns of the chosen basis; `to_simple` maps basis coefficients to simple ones.
  Eigen::MatrixXd x(n, 10);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = np[i];
    const double a = p.x(), b = p.y(), c = p.z();
    if (basis == QuadricBasis::kSimple)
      x.row(i) << 1, a, b, c, 2 * a * b, 2 * b * c, 2 * a * c, a * a, b * b, c * c;
    else
      x.row(i) << 1, a, b, c, 2 * a * b, 2 * b * c, 2 * a * c, a * a + b * b + c * c, a * a - b * b,
          b * b - c * c;
  }
  auto to_simple = [basis](const Vec10& k) {
    // k: (1, x, y, z, 2xy, 2yz, 2xz, t7, t8, t9) -> simple (x^2, y^2, z^2, 2yz, 2xz, 2xy, 2x, 2y,
    // 2z, 1)
    Vec10 s;
    double xx = k[7], yy = k[8], zz = k[9];
    if (basis == QuadricBasis::kPratt) {
      xx = k[7] + k[8];
      yy = k[7] - k[8] + k[9];
      zz = k[7] - k[9];
    }
    s << xx, yy, zz, k[5], k[6], k[4], k[1] / 2, k[2] / 2, k[3] / 2, k[0];
    return s;
  };
  std::optional<Quadric> best;
  double best_score = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd reduced(n, 9);
  for (int term = 0; term < 10; ++term) {
    for (int c = 0, k = 0; c < 10; ++c)
      if (c != term) reduced.col(k++) = x.col(c);
    Eigen::BDCSVD<Eigen::MatrixXd> svd(reduced, Eigen::ComputeThinU | Eigen::ComputeThinV);
    svd.setThreshold(1e-10);  // ill-conditioned terms get zero coefficients, as in the seed
    const Eigen::VectorXd sol = svd.solve(-x.col(term));
    Vec10 k;
    for (int c = 0, j = 0; c < 10; ++c) k[c] = c == term ? 1.0 : sol[j++];
    if (!k.allFinite()) continue;
    const Quadric q = from_simple(to_simple(k));
    const double score = summed_distance(q, np);
    if (score < best_score) {
      best_score = score;
      best = q;
    }
  }
  if (!best) return std::nullopt;
  return denormalise(*best, t);
}

std::optional<Quadric> fit_quadric_taubin(std::span<const Vec3> points) {
  const std::size_t n = points.size();
  if (n < 9) return std::nullopt;
  const Normalisation t = normalisation(points);
  Eigen::Matrix<double, 10, 10> m = Eigen::Matrix<double, 10, 10>::Zero();
  Eigen::Matrix<double, 10, 10> g = Eigen::Matrix<double, 10, 10>::Zero();
  for (const auto& p0 : points) {
    const Vec3 p = (p0 - t.mean) / t.scale;
    const auto r = simple_row(p);
    m.noalias() += r.transpose() * r;
    // Gradient rows of the basis: d/dx, d/dy, d/dz of (x^2, y^2, z^2, 2yz, 2xz, 2xy, 2x, 2y, 2z, 1)
    Eigen::Matrix<double, 3, 10> d = Eigen::Matrix<double, 3, 10>::Zero();
    d(0, 0) = 2 * p.x();
    d(1, 1) = 2 * p.y();
    d(2, 2) = 2 * p.z();
    d(1, 3) = 2 * p.z();
    d(2, 3) = 2 * p.y();
    d(0, 4) = 2 * p.z();
    d(2, 4) = 2 * p.x();
    d(0, 5) = 2 * p.y();
    d(1, 5) = 2 * p.x();
    d(0, 6) = 2;
    d(1, 7) = 2;
    d(2, 8) = 2;
    g.noalias() += d.transpose() * d;
  }
  // Eliminate the constant term (no gradient): c9 = -m(9, 0:9) c / m(9, 9).
  const Eigen::Matrix<double, 9, 9> m11 = m.topLeftCorner<9, 9>();
  const Eigen::Matrix<double, 9, 1> m12 = m.topRightCorner<9, 1>();
  const double m22 = m(9, 9);
  const Eigen::Matrix<double, 9, 9> reduced = m11 - m12 * m12.transpose() / m22;
  const Eigen::Matrix<double, 9, 9> g11 = g.topLeftCorner<9, 9>();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> es(reduced, g11);
  if (es.info() != Eigen::Success) return std::nullopt;
  const Eigen::Matrix<double, 9, 1> c = es.eigenvectors().col(0);
  Vec10 k;
  k.head<9>() = c;
  k[9] = -m12.dot(c) / m22;
  if (!k.allFinite()) return std::nullopt;
  return denormalise(from_simple(k), t);
}

std::vector<Surface> quadric_surfaces(const Quadric& q, std::span<const Vec3> points) {
  std::vector<Surface> out;
  if (points.empty()) return out;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(q.a);
  if (es.info() != Eigen::Success) return out;
  // Order eigenpairs by |lambda|, smallest first.
  std::array<int, 3> idx{0, 1, 2};
  std::sort(idx.begin(), idx.end(), [&](int i, int j) {
    return std::abs(es.eigenvalues()[i]) < std::abs(es.eigenvalues()[j]);
  });
  const Vec3 lam(es.eigenvalues()[idx[0]], es.eigenvalues()[idx[1]], es.eigenvalues()[idx[2]]);
  const Vec3 v0 = es.eigenvectors().col(idx[0]);
  if (!(std::abs(lam[2]) > 0)) return out;
  Vec3 centroid = Vec3::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= double(points.size());

  // Sphere: centre from A x = -b, radius^2 = -Q(x0) / mean(lambda).
  {
    const Vec3 x0 = q.a.ldlt().solve(-q.b);
    const double mean = lam.sum() / 3;
    const double r2 = -q.value(x0) / mean;
    if (x0.allFinite() && lam[0] * lam[2] > 0 && r2 > 0) out.push_back(Sphere{x0, std::sqrt(r2)});
  }
  // Cylinder: the eigenvector of the smallest |lambda| is the axis; centre by pseudo-inverse.
  if (lam[1] * lam[2] > 0) {
    const Eigen::Matrix3d pinv =
        es.eigenvectors().col(idx[1]) * es.eigenvectors().col(idx[1]).transpose() / lam[1] +
        es.eigenvectors().col(idx[2]) * es.eigenvectors().col(idx[2]).transpose() / lam[2];
    const Vec3 x0 = -pinv * q.b;
    const double mean = (lam[1] + lam[2]) / 2;
    const double r2 = -q.value(x0) / mean;
    if (x0.allFinite() && r2 > 0) {
      const Vec3 axis_point = x0 + (centroid - x0).dot(v0) * v0;
      out.push_back(Cylinder{axis_point, v0, std::sqrt(r2)});
    }
  }
  // Cone: two eigenvalues of one sign, the third (the axis) of the other; apex at the centre.
  for (int k = 0; k < 3; ++k) {
    const int a = idx[k], b = idx[(k + 1) % 3], c = idx[(k + 2) % 3];
    const double la = es.eigenvalues()[a], lb = es.eigenvalues()[b], lc = es.eigenvalues()[c];
    if (!(lb * lc > 0 && la * lb < 0)) continue;
    const Vec3 apex = q.a.ldlt().solve(-q.b);
    if (!apex.allFinite()) continue;
    const double tan2 = -la / ((lb + lc) / 2);
    if (!(tan2 > 0)) continue;
    Vec3 axis = es.eigenvectors().col(a);
    double side = 0;
    for (const auto& p : points) side += (p - apex).dot(axis);
    if (side < 0) axis = -axis;
    const double half = std::atan(std::sqrt(tan2));
    if (half > 1e-3 && half < M_PI / 2 - 1e-3) out.push_back(Cone{apex, axis, half});
  }
  return out;
}

}  // namespace c2c
