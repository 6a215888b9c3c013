#include "c2c/snap/snap.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <numeric>

#include "c2c/core/error.h"

namespace c2c {

std::string relation_name(RelationKind k) {
  switch (k) {
    case RelationKind::kParallel:
      return "parallel";
    case RelationKind::kPerpendicular:
      return "perpendicular";
    case RelationKind::kCoplanar:
      return "coplanar";
    case RelationKind::kCoaxial:
      return "coaxial";
    case RelationKind::kConcentric:
      return "concentric";
    case RelationKind::kEqualRadius:
      return "equal_radius";
    case RelationKind::kTangent:
      return "tangent";
    case RelationKind::kIntersectingAxes:
      return "intersecting_axes";
  }
  return "parallel";
}

namespace {

using Vec3 = Eigen::Vector3d;
using Eigen::VectorXd;

// Parameter vector of one face. plane [n, d] (n.x = d); sphere [c, r]; cylinder [p, a, r];
// cone [apex, a, half angle]; torus [c, a, R, r]. Directions are free 3-vectors held at unit
// length by a constraint; surfaces are made from normalised copies.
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
  }
  return 0;
}
int dir_at(SurfaceKind k) {
  return k == SurfaceKind::kPlane ? 0 : k == SurfaceKind::kSphere ? -1 : 3;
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
          x[3] = v.normal.dot(v.point);
        } else if constexpr (std::is_same_v<T, Sphere>) {
          put(0, v.center);
          x[3] = v.radius;
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          put(0, v.axis_point), put(3, v.axis_dir);
          x[6] = v.radius;
        } else if constexpr (std::is_same_v<T, Cone>) {
          put(0, v.apex), put(3, v.axis_dir);
          x[6] = v.half_angle;
        } else {
          put(0, v.center), put(3, v.axis_dir);
          x[6] = v.major_radius, x[7] = v.minor_radius;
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
      const double d = x[3] / len;
      return Plane{centroid - (u.dot(centroid) - d) * u, u};
    }
    case SurfaceKind::kSphere:
      return Sphere{at3(x, 0), x[3]};
    case SurfaceKind::kCylinder:
      return Cylinder{at3(x, 0), at3(x, 3).normalized(), x[6]};
    case SurfaceKind::kCone:
      return Cone{at3(x, 0), at3(x, 3).normalized(), x[6]};
    case SurfaceKind::kTorus:
      return Torus{at3(x, 0), at3(x, 3).normalized(), x[6], x[7]};
  }
  return Sphere{Vec3::Zero(), 0.0};
}

struct FaceVars {
  SurfaceKind kind;
  int at = 0, n = 0;  // offset and size in the joint vector
  std::vector<Vec3> pts;
  double weight = 1;  // points represented per subsample point
  Vec3 centroid;
};

// One equality constraint block g(x) = 0 over the joint vector; faces it reads.
struct Constraint {
  std::function<VectorXd(const VectorXd&)> g;
  std::vector<int> faces;
  int relation = -1;  // index into the relation list; -1 for gauge and unit-length constraints
};

class Problem {
 public:
  std::vector<FaceVars> f;
  VectorXd x0;

  Vec3 dir(const VectorXd& x, int i) const {
    return at3(x.data() + f[i].at + dir_at(f[i].kind), 0).normalized();
  }
  Vec3 pos(const VectorXd& x, int i) const { return at3(x.data() + f[i].at, 0); }
  double scalar(const VectorXd& x, int i, int k) const { return x[f[i].at + k]; }
  // Plane offset along its unit normal.
  double offset(const VectorXd& x, int i) const {
    return x[f[i].at + 3] / at3(x.data() + f[i].at, 0).norm();
  }
  Surface surface(const VectorXd& x, int i) const {
    return unpack(f[i].kind, x.data() + f[i].at, f[i].centroid);
  }

  double rms(const VectorXd& x, int i) const {
    const Surface s = surface(x, i);
    double ss = 0;
    for (const Vec3& p : f[i].pts) ss += std::pow(signed_distance(s, p), 2);
    return std::sqrt(ss / std::max<std::size_t>(1, f[i].pts.size()));
  }

  // Gauss-Newton on the weighted distances with the active constraints, through the KKT system.
  // Faces no relation reads keep their fits.
  VectorXd solve(const std::vector<Constraint>& cons, bool& converged) const {
    VectorXd x = x0;
    const int n = static_cast<int>(x.size());
    std::vector<bool> free(f.size(), false);
    for (const Constraint& c : cons)
      if (c.relation >= 0)
        for (int i : c.faces) free[i] = true;
    converged = false;
    for (int it = 0; it < 15; ++it) {
      Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
      VectorXd grad = VectorXd::Zero(n);
      for (std::size_t i = 0; i < f.size(); ++i) {
        const FaceVars& fv = f[i];
        if (!free[i]) {
          h.block(fv.at, fv.at, fv.n, fv.n).setIdentity();
          continue;
        }
        const int m = static_cast<int>(fv.pts.size());
        Eigen::MatrixXd jac(m, fv.n);
        VectorXd r(m);
        const Surface s0 = surface(x, static_cast<int>(i));
        for (int k = 0; k < m; ++k) r[k] = signed_distance(s0, fv.pts[k]);
        for (int c = 0; c < fv.n; ++c) {
          VectorXd xp = x, xm = x;
          const double step = 1e-6 * std::max(1.0, std::abs(x[fv.at + c]));
          xp[fv.at + c] += step;
          xm[fv.at + c] -= step;
          const Surface sp = surface(xp, static_cast<int>(i)),
                        sm = surface(xm, static_cast<int>(i));
          for (int k = 0; k < m; ++k)
            jac(k, c) =
                (signed_distance(sp, fv.pts[k]) - signed_distance(sm, fv.pts[k])) / (2 * step);
        }
        h.block(fv.at, fv.at, fv.n, fv.n) += fv.weight * jac.transpose() * jac;
        grad.segment(fv.at, fv.n) += fv.weight * jac.transpose() * r;
      }
      std::vector<VectorXd> gv;
      int rows = 0;
      for (const Constraint& c : cons) {
        gv.push_back(c.g(x));
        rows += static_cast<int>(gv.back().size());
      }
      Eigen::MatrixXd gj = Eigen::MatrixXd::Zero(rows, n);
      VectorXd g(rows);
      int row = 0;
      for (std::size_t ci = 0; ci < cons.size(); ++ci) {
        const int m = static_cast<int>(gv[ci].size());
        g.segment(row, m) = gv[ci];
        for (int fi : cons[ci].faces)
          for (int c = 0; c < f[fi].n; ++c) {
            VectorXd xp = x, xm = x;
            const int col = f[fi].at + c;
            const double step = 1e-7 * std::max(1.0, std::abs(x[col]));
            xp[col] += step;
            xm[col] -= step;
            gj.block(row, col, m, 1) = (cons[ci].g(xp) - cons[ci].g(xm)) / (2 * step);
          }
        row += m;
      }
      // Constraint rows scaled like the data block, so that the KKT matrix stays well conditioned.
      const double hmax = h.diagonal().cwiseAbs().maxCoeff() + 1e-300;
      for (std::size_t i = 0; i < f.size(); ++i)
        if (!free[i]) h.block(f[i].at, f[i].at, f[i].n, f[i].n) *= hmax;
      const double damp = 1e-9 * hmax;
      gj *= std::sqrt(hmax);
      g *= std::sqrt(hmax);
      Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + rows, n + rows);
      kkt.topLeftCorner(n, n) = h + damp * Eigen::MatrixXd::Identity(n, n);
      kkt.topRightCorner(n, rows) = gj.transpose();
      kkt.bottomLeftCorner(rows, n) = gj;
      VectorXd rhs(n + rows);
      rhs << -grad, -g;
      const VectorXd sol = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(kkt).solve(rhs);
      const VectorXd dx = sol.head(n);
      if (!dx.allFinite()) return x0;
      x += dx;
      if (dx.norm() < 1e-12 * (1 + x.norm())) break;
    }
    double worst = 0;
    for (const Constraint& c : cons) worst = std::max(worst, c.g(x).cwiseAbs().maxCoeff());
    converged = worst < 1e-9 * (1 + x.cwiseAbs().maxCoeff());
    return x;
  }
};

struct UnionFind {
  std::vector<int> p;
  explicit UnionFind(int n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  int find(int x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  }
  void join(int a, int b) { p[find(a)] = find(b); }
  // Per member: its class's member with the most points (among those `eligible`), or -1.
  template <class Size, class Eligible>
  std::vector<int> largest(const Size& size_of, const Eligible& eligible) {
    std::vector<int> best(p.size(), -1), out(p.size(), -1);
    for (int i = 0; i < static_cast<int>(p.size()); ++i) {
      if (!eligible(i)) continue;
      const int c = find(i);
      if (best[c] < 0 || size_of(i) > size_of(best[c])) best[c] = i;
    }
    for (int i = 0; i < static_cast<int>(p.size()); ++i) out[i] = best[find(i)];
    return out;
  }
};

}  // namespace

SnapResult snap_relations(const std::vector<SnapFace>& faces, const SnapOptions& opt) {
  if (!(opt.noise > 0)) throw Error(ErrorCode::kInternal, "snap_relations: noise must be positive");
  const int nf = static_cast<int>(faces.size());
  Problem pb;
  int total = 0;
  for (const SnapFace& sf : faces) {
    FaceVars fv;
    fv.kind = kind_of(sf.surface);
    fv.at = total;
    fv.n = param_count(fv.kind);
    total += fv.n;
    const std::size_t stride = std::max<std::size_t>(1, sf.points.size() / opt.max_points_per_face);
    for (std::size_t k = 0; k < sf.points.size(); k += stride) fv.pts.push_back(sf.points[k]);
    fv.weight = static_cast<double>(sf.points.size()) / std::max<std::size_t>(1, fv.pts.size());
    fv.centroid = Vec3::Zero();
    for (const Vec3& p : fv.pts) fv.centroid += p;
    fv.centroid /= std::max<std::size_t>(1, fv.pts.size());
    pb.f.push_back(std::move(fv));
  }
  pb.x0.resize(total);
  for (int i = 0; i < nf; ++i) pack(faces[i].surface, pb.x0.data() + pb.f[i].at);

  SnapResult out;
  for (int i = 0; i < nf; ++i) out.rms_before.push_back(pb.rms(pb.x0, i));

  // Gauge and unit-length constraints, always on.
  std::vector<Constraint> base;
  for (int i = 0; i < nf; ++i) {
    const int d = dir_at(pb.f[i].kind);
    if (d < 0) continue;
    const int at = pb.f[i].at + d;
    base.push_back({[at](const VectorXd& x) {
                      return VectorXd::Constant(1, at3(x.data(), at).squaredNorm() - 1);
                    },
                    {i}});
    if (pb.f[i].kind == SurfaceKind::kCylinder) {
      const Vec3 p0 = pb.pos(pb.x0, i), a0 = pb.dir(pb.x0, i);
      const int a = pb.f[i].at;
      base.push_back({[a, p0, a0](const VectorXd& x) {
                        return VectorXd::Constant(1, (at3(x.data(), a) - p0).dot(a0));
                      },
                      {i}});
    }
  }

  // Detection on the input fits.
  const VectorXd& x0 = pb.x0;
  const double sin_tol = std::sin(opt.angle_deg * std::numbers::pi / 180);
  const double dtol = opt.distance_sigmas * opt.noise;
  std::vector<Relation> rel;
  std::vector<Constraint> cons;
  auto size_of = [&faces](int i) { return faces[i].points.size(); };
  auto has_dir = [&pb](int i) { return dir_at(pb.f[i].kind) >= 0; };
  auto is = [&pb](int i, SurfaceKind k) { return pb.f[i].kind == k; };
  auto axial = [&](int i) { return has_dir(i) && !is(i, SurfaceKind::kPlane); };
  // Constraint helpers, evaluated on the current joint vector.
  auto parallel_g = [&pb](int a, int b) {
    const Vec3 ref = pb.dir(pb.x0, a);
    Vec3 u0, v0;
    orthonormal_frame(ref, u0, v0);
    return [&pb, a, b, u0](const VectorXd& x) {
      const Vec3 da = pb.dir(x, a), db = pb.dir(x, b);
      const Vec3 u = (u0 - u0.dot(da) * da).normalized(), v = da.cross(u);
      VectorXd g(2);
      g << db.dot(u), db.dot(v);
      return g;
    };
  };
  auto axis_distance_g = [&pb](int a, int b) {  // b's axis point on a's axis line
    const Vec3 ref = pb.dir(pb.x0, a);
    Vec3 u0, v0;
    orthonormal_frame(ref, u0, v0);
    return [&pb, a, b, u0](const VectorXd& x) {
      const Vec3 da = pb.dir(x, a);
      const Vec3 u = (u0 - u0.dot(da) * da).normalized(), v = da.cross(u);
      const Vec3 w = pb.pos(x, b) - pb.pos(x, a);
      VectorXd g(2);
      g << w.dot(u), w.dot(v);
      return g;
    };
  };
  auto add = [&](RelationKind k, int a, int b, std::function<VectorXd(const VectorXd&)> g) {
    rel.push_back({k, a, b});
    cons.push_back({std::move(g), {a, b}, static_cast<int>(rel.size()) - 1});
  };
  auto axis_line_distance = [&](int a, int b) {
    const Vec3 d = pb.dir(x0, a), w = pb.pos(x0, b) - pb.pos(x0, a);
    return (w - w.dot(d) * d).norm();
  };

  // Parallel classes (spanning stars on the largest member) and perpendicular class roots.
  UnionFind par(nf);
  for (int a = 0; a < nf; ++a)
    for (int b = a + 1; b < nf; ++b)
      if (has_dir(a) && has_dir(b) && pb.dir(x0, a).cross(pb.dir(x0, b)).norm() < sin_tol)
        par.join(a, b);
  const std::vector<int> root = par.largest(size_of, has_dir);
  auto class_root = [&](int i) { return root[i]; };
  for (int i = 0; i < nf; ++i)
    if (has_dir(i) && class_root(i) != i)
      add(RelationKind::kParallel, class_root(i), i, parallel_g(class_root(i), i));
  std::vector<int> roots;
  for (int i = 0; i < nf; ++i)
    if (has_dir(i) && class_root(i) == i) roots.push_back(i);
  for (std::size_t p = 0; p < roots.size(); ++p)
    for (std::size_t q = p + 1; q < roots.size(); ++q) {
      const int a = roots[p], b = roots[q];
      if (std::abs(pb.dir(x0, a).dot(pb.dir(x0, b))) < sin_tol)
        add(RelationKind::kPerpendicular, a, b, [&pb, a, b](const VectorXd& x) {
          return VectorXd::Constant(1, pb.dir(x, a).dot(pb.dir(x, b)));
        });
    }
  // Coplanar planes (same sense) and coaxial axes within a parallel class.
  UnionFind grp(nf);
  for (int a = 0; a < nf; ++a)
    for (int b = a + 1; b < nf; ++b) {
      if (!has_dir(a) || class_root(a) != class_root(b)) continue;
      if (is(a, SurfaceKind::kPlane) && is(b, SurfaceKind::kPlane) &&
          pb.dir(x0, a).dot(pb.dir(x0, b)) > 0 &&
          std::abs(pb.offset(x0, a) - pb.offset(x0, b)) < dtol)
        grp.join(a, b);
      if (axial(a) && axial(b)) {
        // Slack of 5% of the smaller radius among them (a cone's parameter 6 is an angle).
        double rmin = std::numeric_limits<double>::infinity();
        for (int i : {a, b})
          if (!is(i, SurfaceKind::kCone)) rmin = std::min(rmin, pb.scalar(x0, i, 6));
        const double slack = std::isfinite(rmin) ? 0.05 * rmin : 0;
        if (axis_line_distance(a, b) < dtol + slack) grp.join(a, b);
      }
    }
  const auto any = [](int) { return true; };
  const std::vector<int> groot = grp.largest(size_of, any);
  for (int i = 0; i < nf; ++i) {
    const int r = groot[i];
    if (r == i) continue;
    if (is(i, SurfaceKind::kPlane))
      add(RelationKind::kCoplanar, r, i, [&pb, r, i](const VectorXd& x) {
        return VectorXd::Constant(1, pb.offset(x, i) - pb.offset(x, r));
      });
    else
      add(RelationKind::kCoaxial, r, i, axis_distance_g(r, i));
  }
  // Equal radii of cylinders, concentric spheres.
  UnionFind eq(nf);
  for (int a = 0; a < nf; ++a)
    for (int b = a + 1; b < nf; ++b) {
      if (is(a, SurfaceKind::kCylinder) && is(b, SurfaceKind::kCylinder) &&
          std::abs(pb.scalar(x0, a, 6) - pb.scalar(x0, b, 6)) < dtol)
        eq.join(a, b);
      if (is(a, SurfaceKind::kSphere) && is(b, SurfaceKind::kSphere) &&
          (pb.pos(x0, a) - pb.pos(x0, b)).norm() < dtol)
        add(RelationKind::kConcentric, a, b,
            [&pb, a, b](const VectorXd& x) -> VectorXd { return pb.pos(x, a) - pb.pos(x, b); });
    }
  const std::vector<int> eroot = eq.largest(size_of, any);
  for (int i = 0; i < nf; ++i) {
    const int r = eroot[i];
    if (r != i && is(i, SurfaceKind::kCylinder))
      add(RelationKind::kEqualRadius, r, i, [&pb, r, i](const VectorXd& x) {
        return VectorXd::Constant(1, pb.scalar(x, i, 6) - pb.scalar(x, r, 6));
      });
  }
  // Axes that cross within the tolerance cross exactly: two equal cylinders whose axes miss by a
  // hair meet in a nearly singular curve that defeats the surface intersection (a pipe tee).
  for (int a = 0; a < nf; ++a)
    for (int b = a + 1; b < nf; ++b) {
      if (!axial(a) || !axial(b) || class_root(a) == class_root(b)) continue;
      const Vec3 n = pb.dir(x0, a).cross(pb.dir(x0, b));
      if (std::abs((pb.pos(x0, b) - pb.pos(x0, a)).dot(n.normalized())) >= dtol) continue;
      add(RelationKind::kIntersectingAxes, a, b, [&pb, a, b](const VectorXd& x) {
        const Vec3 n = pb.dir(x, a).cross(pb.dir(x, b)).normalized();
        return VectorXd::Constant(1, (pb.pos(x, b) - pb.pos(x, a)).dot(n));
      });
    }
  // Tangency between touching faces.
  for (const auto& pair : opt.adjacent) {
    int a = pair.first,
        b = pair.second;  // not a structured binding: clang 14's lambdas cannot capture one
    if (a < 0 || b < 0 || a >= nf || b >= nf || a == b) continue;
    if (pb.f[a].kind > pb.f[b].kind) std::swap(a, b);  // a is the lower kind
    const SurfaceKind ka = pb.f[a].kind, kb = pb.f[b].kind;
    using SK = SurfaceKind;
    if (ka == SK::kPlane && (kb == SK::kCylinder || kb == SK::kSphere || kb == SK::kTorus)) {
      // Height of b's centre / axis above the plane, and the radius that should match it.
      const double h = pb.dir(x0, a).dot(pb.pos(x0, b)) - pb.offset(x0, a);
      const int rk = kb == SK::kCylinder ? 6 : kb == SK::kSphere ? 3 : 7;
      const double r = pb.scalar(x0, b, rk);
      const double align = kb == SK::kCylinder ? std::abs(pb.dir(x0, a).dot(pb.dir(x0, b)))
                           : kb == SK::kTorus  ? pb.dir(x0, a).cross(pb.dir(x0, b)).norm()
                                               : 0;
      if (align > sin_tol || std::abs(std::abs(h) - r) > dtol) continue;
      const double s = h >= 0 ? 1 : -1;
      add(RelationKind::kTangent, a, b, [&pb, a, b, rk, s](const VectorXd& x) {
        return VectorXd::Constant(
            1, pb.dir(x, a).dot(pb.pos(x, b)) - pb.offset(x, a) - s * pb.scalar(x, b, rk));
      });
    } else if (ka == SK::kCylinder && kb == SK::kCylinder) {
      if (pb.dir(x0, a).cross(pb.dir(x0, b)).norm() > sin_tol) continue;
      const double dist = axis_line_distance(a, b), ra = pb.scalar(x0, a, 6),
                   rb = pb.scalar(x0, b, 6);
      const double s = std::abs(dist - (ra + rb)) < std::abs(dist - std::abs(ra - rb)) ? 1 : -1;
      if (std::abs(dist - std::abs(ra + s * rb)) > dtol || dist < dtol) continue;
      const double sgn = ra >= rb ? 1 : -1;
      add(RelationKind::kTangent, a, b, [&pb, a, b, s, sgn](const VectorXd& x) {
        const Vec3 d = pb.dir(x, a), w = pb.pos(x, b) - pb.pos(x, a);
        const double dist = (w - w.dot(d) * d).norm();
        const double ra = pb.scalar(x, a, 6), rb = pb.scalar(x, b, 6);
        return VectorXd::Constant(1, dist - (s > 0 ? ra + rb : sgn * (ra - rb)));
      });
    } else if (ka == SK::kSphere && kb == SK::kCylinder) {
      const Vec3 d = pb.dir(x0, b), w = pb.pos(x0, a) - pb.pos(x0, b);
      if ((w - w.dot(d) * d).norm() > dtol ||
          std::abs(pb.scalar(x0, a, 3) - pb.scalar(x0, b, 6)) > dtol)
        continue;
      auto on_axis = axis_distance_g(b, a);
      add(RelationKind::kTangent, a, b, [&pb, a, b, on_axis](const VectorXd& x) {
        VectorXd g(3);
        g << on_axis(x), pb.scalar(x, a, 3) - pb.scalar(x, b, 6);
        return g;
      });
    } else if (ka == SK::kCylinder && kb == SK::kTorus) {
      if (pb.dir(x0, a).cross(pb.dir(x0, b)).norm() > sin_tol || axis_line_distance(a, b) > dtol)
        continue;
      const double rc = pb.scalar(x0, a, 6), big = pb.scalar(x0, b, 6), small = pb.scalar(x0, b, 7);
      const double s = std::abs(big + small - rc) < std::abs(big - small - rc) ? 1 : -1;
      if (std::abs(big + s * small - rc) > dtol) continue;
      auto par_g = parallel_g(a, b);
      auto on_axis = axis_distance_g(a, b);
      add(RelationKind::kTangent, a, b, [&pb, a, b, s, par_g, on_axis](const VectorXd& x) {
        VectorXd g(5);
        g << par_g(x), on_axis(x), pb.scalar(x, b, 6) + s * pb.scalar(x, b, 7) - pb.scalar(x, a, 6);
        return g;
      });
    } else if (ka == SK::kPlane && kb == SK::kCone) {
      const Vec3 n = pb.dir(x0, a), d = pb.dir(x0, b);
      const double h = n.dot(pb.pos(x0, b)) - pb.offset(x0, a);
      if (std::abs(h) > dtol ||
          std::abs(std::abs(n.dot(d)) - std::sin(pb.scalar(x0, b, 6))) > sin_tol)
        continue;
      const double s = n.dot(d) >= 0 ? 1 : -1;
      add(RelationKind::kTangent, a, b, [&pb, a, b, s](const VectorXd& x) {
        const Vec3 n = pb.dir(x, a), d = pb.dir(x, b);
        VectorXd g(2);
        g << n.dot(pb.pos(x, b)) - pb.offset(x, a), s * n.dot(d) - std::sin(pb.scalar(x, b, 6));
        return g;
      });
    }
  }

  // Solve; while a face's residual grows past its bound, drop that face's weakest relation.
  std::vector<bool> active(rel.size(), true);
  VectorXd x = x0;
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    if (opt.time_limit_s > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
            opt.time_limit_s) {
      x = x0;  // out of time: the fits stay as they were, no relation is claimed
      std::fill(active.begin(), active.end(), false);
      break;
    }
    std::vector<Constraint> now = base;
    for (const Constraint& c : cons)
      if (active[c.relation]) now.push_back(c);
    bool converged = false;
    x = pb.solve(now, converged);
    int worst = -1;
    double excess = 0;
    for (int i = 0; i < nf; ++i) {
      const double bound =
          std::sqrt(std::pow(out.rms_before[i], 2) + std::pow(opt.growth_sigmas * opt.noise, 2));
      const double r = pb.rms(x, i);
      if (r > bound && r / bound > excess) {
        excess = r / bound;
        worst = i;
      }
    }
    if (converged && worst < 0) break;
    if (worst < 0) {  // no convergence: suspect the face the iteration moved most
      for (int i = 0; i < nf; ++i) {
        const double change = pb.rms(x, i) / std::max(out.rms_before[i], 1e-300);
        const bool related = std::any_of(rel.begin(), rel.end(), [&](const Relation& q) {
          return active[&q - rel.data()] && (q.a == i || q.b == i);
        });
        if (related && (worst < 0 || !(change <= excess))) {
          excess = change;
          worst = i;
        }
      }
    }
    // The last-detected active relation on the worst face (or any, when the solve failed).
    int drop = -1;
    for (int k = static_cast<int>(rel.size()) - 1; k >= 0 && drop < 0; --k)
      if (active[k] && (worst < 0 || rel[k].a == worst || rel[k].b == worst)) drop = k;
    if (drop < 0) {
      x = x0;  // nothing left to drop: keep the unsnapped fits
      break;
    }
    active[drop] = false;
  }
  for (std::size_t k = 0; k < rel.size(); ++k)
    (active[k] ? out.relations : out.dropped).push_back(rel[k]);
  for (int i = 0; i < nf; ++i) {
    out.surfaces.push_back(pb.surface(x, i));
    out.rms_after.push_back(pb.rms(x, i));
  }
  return out;
}

}  // namespace c2c
