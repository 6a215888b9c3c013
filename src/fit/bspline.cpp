#include "c2c/fit/bspline.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/Splines>
#include <vector>

namespace c2c {

namespace {

constexpr int kP = BSpline::kDegree;
using Basis = Eigen::Spline<double, 1, kP>;

// The kP + 1 basis functions not zero at t, from index `first`, and their first two derivatives:
// d(k, r) is the k-th derivative of basis function first + r.
struct Span {
  int first;
  Eigen::Array<double, 3, kP + 1, Eigen::RowMajor> d;
};

double clamp_to(const BSpline::Knots& knots, double t) {
  return std::clamp(t, knots(0), knots(knots.size() - 1));
}

Span span_at(const BSpline::Knots& knots, double t) {
  t = clamp_to(knots, t);
  Span s;
  s.first = static_cast<int>(Basis::Span(t, kP, knots)) - kP;
  s.d = Basis::BasisFunctionDerivatives(t, 2, kP, knots);
  return s;
}

// The fitted points in the base frame: parameters (u, v) and height w.
struct Local {
  std::vector<Eigen::Vector3d> uvw;
  Eigen::Vector3d origin, u_axis, v_axis;
  double u_lo, u_hi, v_lo, v_hi;
};

// Weighted least squares of the heights on a (spans_u x spans_v) uniform grid, with the
// smoothing penalty on second differences.
BSpline solve_heights(const Local& in, int spans_u, int spans_v, const std::vector<double>& w) {
  BSpline s{in.origin,
            in.u_axis,
            in.v_axis,
            uniform_knots(in.u_lo, in.u_hi, spans_u),
            uniform_knots(in.v_lo, in.v_hi, spans_v),
            {}};
  const int nu = spans_u + kP, nv = spans_v + kP, nc = nu * nv;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(nc, nc);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nc);
  double weight_sum = 0;
  int idx[(kP + 1) * (kP + 1)];
  double e[(kP + 1) * (kP + 1)];
  for (std::size_t k = 0; k < in.uvw.size(); ++k) {
    const Span a = span_at(s.knots_u, in.uvw[k][0]);
    const Span b = span_at(s.knots_v, in.uvw[k][1]);
    int q = 0;
    for (int i = 0; i <= kP; ++i)
      for (int j = 0; j <= kP; ++j, ++q) {
        idx[q] = (a.first + i) * nv + b.first + j;
        e[q] = a.d(0, i) * b.d(0, j);
      }
    for (int x = 0; x < q; ++x) {
      rhs(idx[x]) += w[k] * e[x] * in.uvw[k][2];
      for (int y = 0; y < q; ++y) m(idx[x], idx[y]) += w[k] * e[x] * e[y];
    }
    weight_sum += w[k];
  }
  // The penalty is small against the data (1e-3 of a point's weight per pole): it settles only
  // what the points leave free, as a plane does past its last point.
  const double lambda = 1e-3 * weight_sum / nc;
  auto add_difference = [&](std::initializer_list<std::pair<int, double>> terms, double scale) {
    for (const auto& [r, cr] : terms)
      for (const auto& [c, cc] : terms) m(r, c) += scale * lambda * cr * cc;
  };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const int c = i * nv + j;
      if (i > 0 && i + 1 < nu) add_difference({{c - nv, 1}, {c, -2}, {c + nv, 1}}, 1);
      if (j > 0 && j + 1 < nv) add_difference({{c - 1, 1}, {c, -2}, {c + 1, 1}}, 1);
      if (i + 1 < nu && j + 1 < nv)
        add_difference({{c, 1}, {c + 1, -1}, {c + nv, -1}, {c + nv + 1, 1}}, 2);
    }
  m.diagonal().array() += 1e-12 * m.diagonal().mean();
  const Eigen::VectorXd h = m.ldlt().solve(rhs);
  s.heights =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          h.data(), nu, nv);
  return s;
}

// The fit at one knot grid: a plain pass, then one with each point weighted by 1 / (1 + slope^2)
// there, which makes its vertical residual stand for the orthogonal one.
BSpline fit_grid(const Local& in, int spans_u, int spans_v) {
  std::vector<double> w(in.uvw.size(), 1.0);
  BSpline s = solve_heights(in, spans_u, spans_v, w);
  for (std::size_t k = 0; k < in.uvw.size(); ++k) {
    const BSplineJet j = evaluate(s, in.uvw[k][0], in.uvw[k][1]);
    const Eigen::Vector3d n = s.u_axis.cross(s.v_axis);
    const double hu = j.du.dot(n), hv = j.dv.dot(n);
    w[k] = 1 / (1 + hu * hu + hv * hv);
  }
  return solve_heights(in, spans_u, spans_v, w);
}

double rms_of(const BSpline& s, std::span<const Eigen::Vector3d> points) {
  double sum = 0;
  for (const auto& p : points) {
    const double d = signed_distance(s, p);
    sum += d * d;
  }
  return std::sqrt(sum / static_cast<double>(points.size()));
}

}  // namespace

BSplineJet evaluate(const BSpline& s, double u, double v) {
  u = clamp_to(s.knots_u, u);
  v = clamp_to(s.knots_v, v);
  const Span a = span_at(s.knots_u, u), b = span_at(s.knots_v, v);
  double h[3][3] = {};
  for (int i = 0; i <= kP; ++i)
    for (int j = 0; j <= kP; ++j) {
      const double pole_h = s.heights(a.first + i, b.first + j);
      for (int ku = 0; ku <= 2; ++ku)
        for (int kv = 0; ku + kv <= 2; ++kv) h[ku][kv] += a.d(ku, i) * b.d(kv, j) * pole_h;
    }
  const Eigen::Vector3d n = s.u_axis.cross(s.v_axis);
  return {s.origin + u * s.u_axis + v * s.v_axis + h[0][0] * n,
          s.u_axis + h[1][0] * n,
          s.v_axis + h[0][1] * n,
          h[2][0] * n,
          h[1][1] * n,
          h[0][2] * n};
}

Eigen::Vector3d normal_at(const BSpline& s, double u, double v) {
  const BSplineJet j = evaluate(s, u, v);
  return j.du.cross(j.dv).normalized();
}

Eigen::Vector2d foot_parameters(const BSpline& s, const Eigen::Vector3d& p) {
  auto clamp2 = [&s](const Eigen::Vector2d& x) {
    return Eigen::Vector2d(clamp_to(s.knots_u, x[0]), clamp_to(s.knots_v, x[1]));
  };
  const Eigen::Vector3d w = p - s.origin;
  Eigen::Vector2d x = clamp2({w.dot(s.u_axis), w.dot(s.v_axis)});
  const double size = (s.knots_u(s.knots_u.size() - 1) - s.knots_u(0)) +
                      (s.knots_v(s.knots_v.size() - 1) - s.knots_v(0));
  BSplineJet j = evaluate(s, x[0], x[1]);
  double dist2 = (j.point - p).squaredNorm();
  for (int it = 0; it < 20; ++it) {
    const Eigen::Vector3d r = j.point - p;
    const Eigen::Vector2d g(r.dot(j.du), r.dot(j.dv));
    Eigen::Matrix2d h;
    h << j.du.dot(j.du) + r.dot(j.duu), j.du.dot(j.dv) + r.dot(j.duv),
        j.du.dot(j.dv) + r.dot(j.duv), j.dv.dot(j.dv) + r.dot(j.dvv);
    if (h(0, 0) <= 0 || h.determinant() <= 0)  // not convex here: Gauss-Newton
      h << j.du.dot(j.du), j.du.dot(j.dv), j.du.dot(j.dv), j.dv.dot(j.dv);
    // A coordinate on the domain's border whose descent leads out of it stays there; the step
    // is Newton's in the other alone (projected Newton).
    const double lo[2] = {s.knots_u(0), s.knots_v(0)};
    const double hi[2] = {s.knots_u(s.knots_u.size() - 1), s.knots_v(s.knots_v.size() - 1)};
    bool held[2];
    for (int k = 0; k < 2; ++k)
      held[k] = (x[k] <= lo[k] && g[k] > 0) || (x[k] >= hi[k] && g[k] < 0);
    if (held[0] && held[1]) break;  // a corner of the domain
    Eigen::Vector2d step = Eigen::Vector2d::Zero();
    if (held[0] || held[1]) {
      const int k = held[0] ? 1 : 0;
      step[k] = -g[k] / h(k, k);
    } else {
      step = -h.inverse() * g;
    }
    // Steps are halved while they lengthen the distance, except the small last ones of the
    // quadratic convergence, whose effect on the distance rounding hides.
    const bool small = step.norm() < 1e-6 * size;
    bool improved = false;
    for (int halving = 0; halving < 8 && !improved; ++halving, step *= 0.5) {
      const Eigen::Vector2d next = clamp2(x + step);
      const BSplineJet jn = evaluate(s, next[0], next[1]);
      const double d2 = (jn.point - p).squaredNorm();
      if (small || d2 <= dist2) {
        improved = (next - x).norm() > 1e-12 * size;
        x = next;
        j = jn;
        dist2 = d2;
        break;
      }
    }
    if (!improved) break;
  }
  return x;
}

BSpline::Knots greville(const BSpline::Knots& knots) {
  BSpline::Knots g(knots.size() - kP - 1);
  for (int i = 0; i < g.size(); ++i) g(i) = knots.segment(i + 1, kP).sum() / kP;
  return g;
}

BSpline::Knots uniform_knots(double lo, double hi, int spans) {
  BSpline::Knots k(spans + 2 * kP + 1);
  for (int i = 0; i < k.size(); ++i) {
    const int s = std::clamp(i - kP, 0, spans);
    k(i) = lo + (hi - lo) * s / spans;
  }
  return k;
}

Eigen::Vector3d pole(const BSpline& s, int i, int j) {
  const BSpline::Knots a = greville(s.knots_u), b = greville(s.knots_v);
  return s.origin + a(i) * s.u_axis + b(j) * s.v_axis + s.heights(i, j) * s.u_axis.cross(s.v_axis);
}

std::optional<FitResult> fit_bspline(std::span<const Eigen::Vector3d> points,
                                     const BSplineFitOptions& options) {
  if (points.size() < 50) return std::nullopt;
  const std::size_t stride = (points.size() + options.max_points - 1) / options.max_points;
  std::vector<Eigen::Vector3d> sub;
  for (std::size_t i = 0; i < points.size(); i += stride) sub.push_back(points[i]);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : sub) c += p;
  c /= static_cast<double>(sub.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : sub) cov += (p - c) * (p - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  if (!(eig.eigenvalues()[1] > 1e-12 * eig.eigenvalues()[2])) return std::nullopt;
  Local in;
  in.origin = c;
  in.u_axis = eig.eigenvectors().col(2);
  in.v_axis = eig.eigenvectors().col(0).cross(in.u_axis);
  in.u_lo = in.v_lo = INFINITY;
  in.u_hi = in.v_hi = -INFINITY;
  const Eigen::Vector3d n = in.u_axis.cross(in.v_axis);
  for (const auto& p : sub) {
    const Eigen::Vector3d q(in.u_axis.dot(p - c), in.v_axis.dot(p - c), n.dot(p - c));
    in.uvw.push_back(q);
    in.u_lo = std::min(in.u_lo, q[0]);
    in.u_hi = std::max(in.u_hi, q[0]);
    in.v_lo = std::min(in.v_lo, q[1]);
    in.v_hi = std::max(in.v_hi, q[1]);
  }
  const double eu = in.u_hi - in.u_lo, ev = in.v_hi - in.v_lo;
  const double margin = options.margin * std::max(eu, ev);
  in.u_lo -= margin;
  in.u_hi += margin;
  in.v_lo -= margin;
  in.v_hi += margin;
  // Uniform refinement: the longer side's spans double while the points can carry the poles (8
  // points a pole) and the residual stays above the noise and falls by 3% or more.
  std::optional<BSpline> best;
  double best_rms = INFINITY;
  for (int spans = 1; spans <= options.max_spans; spans *= 2) {
    const int su = eu >= ev ? spans : std::max(1, static_cast<int>(std::lround(spans * eu / ev)));
    const int sv = ev > eu ? spans : std::max(1, static_cast<int>(std::lround(spans * ev / eu)));
    if (best && static_cast<std::size_t>(8 * (su + kP) * (sv + kP)) > sub.size()) break;
    BSpline s = fit_grid(in, su, sv);
    const double rms = rms_of(s, sub);
    if (best && rms > 0.97 * best_rms) break;
    best = std::move(s);
    best_rms = rms;
    if (rms <= 1.05 * options.noise) break;
  }
  for (const auto& q : in.uvw) {
    const BSplineJet j = evaluate(*best, q[0], q[1]);
    if (std::hypot(j.du.dot(n), j.dv.dot(n)) > options.max_slope) return std::nullopt;
  }
  return make_result(*best, points);
}

}  // namespace c2c
