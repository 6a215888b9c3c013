#include "problem.h"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <optional>
#include <tuple>
#include <utility>

#include "c2c/core/error.h"

namespace c2c::snap_detail {

namespace {

// The constraints' block of the KKT matrix gets -this times the data block's largest diagonal:
// small against every constraint's scale, so that a constraint holds to about this relative
// error after one step; the projection steps after Gauss-Newton make it exact.
constexpr double kKktRegularisation = 1e-10;

int param_count(SurfaceKind k) {
  switch (k) {
    case SurfaceKind::kPlane:
      return 4;
    case SurfaceKind::kSphere:
      return 4;
    case SurfaceKind::kCylinder:
      return 7;
    case SurfaceKind::kCone:
      return 7;
    case SurfaceKind::kTorus:
      return 8;
    case SurfaceKind::kBSpline:  // refused by Problem's constructor
      return 0;
  }
  return 0;
}

void pack(const Surface& s, double* x) {
  std::visit(
      [x](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        auto put = [x](int at, const Vec3& w) {
          x[at] = w.x(), x[at + 1] = w.y(), x[at + 2] = w.z();
        };
        if constexpr (std::is_same_v<T, Plane>) {
          put(0, v.normal);
          x[kPlaneOffsetAt] = v.normal.dot(v.point);
        } else if constexpr (std::is_same_v<T, Sphere>) {
          put(0, v.center);
          x[kSphereRadiusAt] = v.radius;
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          put(0, v.axis_point), put(3, v.axis_dir);
          x[kCylinderRadiusAt] = v.radius;
        } else if constexpr (std::is_same_v<T, Cone>) {
          put(0, v.apex), put(3, v.axis_dir);
          x[kConeAngleAt] = v.half_angle;
        } else if constexpr (std::is_same_v<T, Torus>) {
          put(0, v.center), put(3, v.axis_dir);
          x[kTorusMajorAt] = v.major_radius, x[kTorusMinorAt] = v.minor_radius;
        }
      },
      s);
}

Vec3 at3(const double* x, int i) { return {x[i], x[i + 1], x[i + 2]}; }

Surface unpack(SurfaceKind k, const double* x, const Vec3& centroid) {
  switch (k) {
    case SurfaceKind::kPlane: {
      const Vec3 n = at3(x, 0);
      const double len = n.norm();
      const Vec3 u = n / len;
      const double d = x[kPlaneOffsetAt] / len;
      return Plane{centroid - (u.dot(centroid) - d) * u, u};
    }
    case SurfaceKind::kSphere:
      return Sphere{at3(x, 0), x[kSphereRadiusAt]};
    case SurfaceKind::kCylinder:
      return Cylinder{at3(x, 0), at3(x, 3).normalized(), x[kCylinderRadiusAt]};
    case SurfaceKind::kCone:
      return Cone{at3(x, 0), at3(x, 3).normalized(), x[kConeAngleAt]};
    case SurfaceKind::kTorus:
      return Torus{at3(x, 0), at3(x, 3).normalized(), x[kTorusMajorAt], x[kTorusMinorAt]};
    case SurfaceKind::kBSpline:  // refused by Problem's constructor
      break;
  }
  return Sphere{Vec3::Zero(), 0.0};
}

}  // namespace

Problem::Problem(const std::vector<SnapFace>& faces, std::size_t max_points) {
  int total = 0;
  for (const SnapFace& sf : faces) {
    FaceVars fv;
    fv.kind = kind_of(sf.surface);
    if (fv.kind == SurfaceKind::kBSpline)
      throw Error(ErrorCode::kInternal, "snap_relations: B-spline faces are not snapped");
    fv.at = total;
    fv.n = param_count(fv.kind);
    total += fv.n;
    const std::size_t stride = std::max<std::size_t>(1, sf.points.size() / max_points);
    for (std::size_t k = 0; k < sf.points.size(); k += stride) fv.pts.push_back(sf.points[k]);
    fv.weight = static_cast<double>(sf.points.size()) / std::max<std::size_t>(1, fv.pts.size());
    fv.centroid = Vec3::Zero();
    for (const Vec3& p : fv.pts) fv.centroid += p;
    fv.centroid /= std::max<std::size_t>(1, fv.pts.size());
    f_.push_back(std::move(fv));
  }
  x0_.resize(total);
  for (std::size_t i = 0; i < faces.size(); ++i) pack(faces[i].surface, x0_.data() + f_[i].at);
}

// The direction's offset in a face's block (-1: a sphere has none).
int Problem::dir_at(int i) const {
  return kind(i) == SurfaceKind::kPlane ? 0 : kind(i) == SurfaceKind::kSphere ? -1 : 3;
}

Vec3 Problem::dir(const VectorXd& x, int i) const {
  return at3(x.data() + f_[i].at + dir_at(i), 0).normalized();
}

Vec3 Problem::pos(const VectorXd& x, int i) const { return at3(x.data() + f_[i].at, 0); }

double Problem::offset(const VectorXd& x, int i) const {
  return x[f_[i].at + kPlaneOffsetAt] / at3(x.data() + f_[i].at, 0).norm();
}

double Problem::radius(const VectorXd& x, int i) const {
  return x[f_[i].at + (kind(i) == SurfaceKind::kSphere ? kSphereRadiusAt : kCylinderRadiusAt)];
}

Surface Problem::surface(const VectorXd& x, int i) const {
  return unpack(f_[i].kind, x.data() + f_[i].at, f_[i].centroid);
}

double Problem::rms(const VectorXd& x, int i) const {
  const Surface s = surface(x, i);
  double ss = 0;
  for (const Vec3& p : f_[i].pts) ss += std::pow(signed_distance(s, p), 2);
  return std::sqrt(ss / std::max<std::size_t>(1, f_[i].pts.size()));
}

std::vector<Constraint> Problem::gauge() const {
  std::vector<Constraint> out;
  for (int i = 0; i < faces(); ++i) {
    const int d = dir_at(i);
    if (d < 0) continue;
    const int at = f_[i].at + d;
    out.push_back({[at](const VectorXd& x) {
                     return VectorXd::Constant(1, at3(x.data(), at).squaredNorm() - 1);
                   },
                   {i}});
    if (kind(i) == SurfaceKind::kCylinder) {  // the axis point slides only across the axis
      const Vec3 p0 = pos(x0_, i), a0 = dir(x0_, i);
      const int a = f_[i].at;
      out.push_back({[a, p0, a0](const VectorXd& x) {
                       return VectorXd::Constant(1, (at3(x.data(), a) - p0).dot(a0));
                     },
                     {i}});
    }
  }
  return out;
}

namespace {

// Which faces move in a solve and where: each moving face's first column, -1 for a face that
// keeps its fit; and the constraints that read a moving face.
struct Layout {
  std::vector<int> col;
  int n = 0;
  std::vector<const Constraint*> live;
};

// f with parameter `at` of xw moved up and down by a step relative to its size, and the step.
template <class F>
auto central(VectorXd& xw, int at, double rel, const F& f) {
  const double keep = xw[at], step = rel * std::max(1.0, std::abs(keep));
  xw[at] = keep + step;
  auto plus = f();
  xw[at] = keep - step;
  auto minus = f();
  xw[at] = keep;
  return std::make_tuple(std::move(plus), std::move(minus), step);
}

// The Gauss-Newton data block at x: the lower triangle of J^T W J over the moving faces (with a
// tiny ridge) into `h`, J^T W r into `grad`; returns the largest diagonal entry.
double data_block(const std::vector<FaceVars>& f, const VectorXd& x, const Layout& lay,
                  std::vector<Eigen::Triplet<double>>& h, VectorXd& grad) {
  std::vector<Eigen::MatrixXd> blocks;
  VectorXd xw = x;
  grad = VectorXd::Zero(lay.n);
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (lay.col[i] < 0) continue;
    const FaceVars& fv = f[i];
    const int m = static_cast<int>(fv.pts.size());
    const auto surface_at = [&fv](const VectorXd& v) {
      return unpack(fv.kind, v.data() + fv.at, fv.centroid);
    };
    Eigen::MatrixXd jac(m, fv.n);
    VectorXd r(m);
    const Surface s0 = surface_at(x);
    for (int k = 0; k < m; ++k) r[k] = signed_distance(s0, fv.pts[k]);
    for (int c = 0; c < fv.n; ++c) {
      const auto [sp, sm, step] = central(xw, fv.at + c, 1e-6, [&] { return surface_at(xw); });
      for (int k = 0; k < m; ++k)
        jac(k, c) = (signed_distance(sp, fv.pts[k]) - signed_distance(sm, fv.pts[k])) / (2 * step);
    }
    blocks.push_back(fv.weight * jac.transpose() * jac);
    grad.segment(lay.col[i], fv.n) = fv.weight * jac.transpose() * r;
  }
  double hmax = 1e-300;
  for (const Eigen::MatrixXd& b : blocks) hmax = std::max(hmax, b.diagonal().maxCoeff());
  h.clear();
  for (std::size_t i = 0, b = 0; i < f.size(); ++i) {
    if (lay.col[i] < 0) continue;
    for (int r = 0; r < f[i].n; ++r)
      for (int c = 0; c <= r; ++c)
        if (const double v = blocks[b](r, c) + (r == c ? 1e-9 * hmax : 0); v != 0)
          h.emplace_back(lay.col[i] + r, lay.col[i] + c, v);
    ++b;
  }
  return hmax;
}

// The step dx minimising dx^T H dx / 2 + grad^T dx with the live constraints linearised at x
// holding, through the KKT system; nothing when it cannot be factored.
std::optional<VectorXd> kkt_step(const std::vector<FaceVars>& f, const VectorXd& x,
                                 const Layout& lay, std::vector<Eigen::Triplet<double>> kkt,
                                 const VectorXd& grad, double hmax) {
  const int n = lay.n;
  std::vector<VectorXd> gv;
  int rows = 0;
  for (const Constraint* c : lay.live) {
    gv.push_back(c->g(x));
    rows += static_cast<int>(gv.back().size());
  }
  // Constraint rows scaled like the data block, so that the KKT matrix stays well conditioned.
  VectorXd rhs(n + rows), xw = x;
  rhs.head(n) = -grad;
  int row = 0;
  for (std::size_t ci = 0; ci < lay.live.size(); ++ci) {
    const Constraint& con = *lay.live[ci];
    const int m = static_cast<int>(gv[ci].size());
    rhs.segment(n + row, m) = -std::sqrt(hmax) * gv[ci];
    for (int fi : con.faces)
      for (int c = 0; c < f[fi].n && lay.col[fi] >= 0; ++c) {
        const auto [gp, gm, step] = central(xw, f[fi].at + c, 1e-7, [&] { return con.g(xw); });
        const VectorXd d = std::sqrt(hmax) * (gp - gm) / (2 * step);
        for (int k = 0; k < m; ++k)
          if (d[k] != 0) kkt.emplace_back(n + row + k, lay.col[fi] + c, d[k]);
      }
    // A small negative diagonal makes the system quasi-definite: factorable as it is, and
    // solvable with redundant constraints (parallel a-b, b-c and a-c).
    for (int k = 0; k < m; ++k)
      kkt.emplace_back(n + row + k, n + row + k, -kKktRegularisation * hmax);
    row += m;
  }
  Eigen::SparseMatrix<double> a(n + rows, n + rows);
  a.setFromTriplets(kkt.begin(), kkt.end());
  // In the natural order the block-diagonal, positive definite data block is eliminated first
  // (a fill-reducing order would pivot on the constraints' tiny diagonal and lose H's digits).
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>>
      ldlt(a);
  if (ldlt.info() != Eigen::Success) return std::nullopt;
  // Iterative refinement against the system without the regularisation: the constraints hold
  // to its square after each step.
  VectorXd sol = ldlt.solve(rhs);
  for (int refine = 0; refine < 2; ++refine) {
    VectorXd r = rhs - a.selfadjointView<Eigen::Lower>() * sol;
    r.tail(rows) -= kKktRegularisation * hmax * sol.tail(rows);
    sol += ldlt.solve(r);
  }
  if (!sol.head(n).allFinite()) return std::nullopt;
  return VectorXd(sol.head(n));
}

}  // namespace

// x plus the step on the moving faces, each direction back at unit length (a plane's offset
// scaled with its normal): the surfaces are those of the step, the unit-length constraints hold.
void Problem::advance(VectorXd& x, const std::vector<int>& col, const VectorXd& dx,
                      double& moved) const {
  moved = 0;
  for (std::size_t i = 0; i < f_.size(); ++i) {
    if (col[i] < 0) continue;
    const FaceVars& fv = f_[i];
    x.segment(fv.at, fv.n) += dx.segment(col[i], fv.n);
    moved += dx.segment(col[i], fv.n).squaredNorm();
    const int d = dir_at(static_cast<int>(i));
    if (d < 0) continue;
    const double len = at3(x.data(), fv.at + d).norm();
    x.segment(fv.at + d, 3) /= len;
    if (fv.kind == SurfaceKind::kPlane) x[fv.at + kPlaneOffsetAt] /= len;
  }
  moved = std::sqrt(moved);
}

std::vector<bool> Problem::read_by(const std::vector<Constraint>& cons) const {
  std::vector<bool> out(f_.size(), false);
  for (const Constraint& c : cons)
    if (c.relation >= 0)
      for (int i : c.faces) out[i] = true;
  return out;
}

VectorXd Problem::solve(const std::vector<Constraint>& cons, const std::vector<bool>& moving,
                        const VectorXd& start, bool& converged) const {
  // Only the moving faces and the constraints on them enter the system: a relation checked on
  // its own two faces costs two faces, not the whole part.
  Layout lay;
  lay.col.assign(f_.size(), -1);
  for (std::size_t i = 0; i < f_.size(); ++i)
    if (moving[i]) lay.col[i] = std::exchange(lay.n, lay.n + f_[i].n);
  for (const Constraint& c : cons)
    if (std::any_of(c.faces.begin(), c.faces.end(), [&lay](int i) { return lay.col[i] >= 0; }))
      lay.live.push_back(&c);
  const auto violation = [&cons](const VectorXd& x) {  // NaN where any constraint is NaN
    double worst = 0;
    for (const Constraint& c : cons)
      if (const double v = c.g(x).cwiseAbs().maxCoeff(); !(v <= worst)) worst = v;
    return worst;
  };
  converged = false;
  VectorXd x = start, grad;
  const double exact = 1e-9 * (1 + x0_.cwiseAbs().maxCoeff());
  std::vector<Eigen::Triplet<double>> h;
  double hmax = 0, moved = 0;
  // Gauss-Newton until the step is small against the part (on small noisy faces it converges
  // only linearly); then, with the last data block, steps onto the constraints alone, which
  // converge quadratically: the relations hold exactly, the fit is optimal to the step.
  for (int it = 0; it < 15 && lay.n > 0; ++it) {
    hmax = data_block(f_, x, lay, h, grad);
    const std::optional<VectorXd> dx = kkt_step(f_, x, lay, h, grad, hmax);
    if (!dx) return start;
    advance(x, lay.col, *dx, moved);
    if (moved < 1e-8 * (1 + x.norm())) break;
  }
  for (int it = 0; it < 4 && lay.n > 0 && violation(x) >= exact; ++it) {
    const std::optional<VectorXd> dx = kkt_step(f_, x, lay, h, VectorXd::Zero(lay.n), hmax);
    if (!dx) return start;
    advance(x, lay.col, *dx, moved);
  }
  converged = violation(x) < exact;
  return x;
}

}  // namespace c2c::snap_detail
