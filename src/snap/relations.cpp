#include "relations.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <tuple>

#include "c2c/core/union_find.h"

namespace c2c::snap_detail {

namespace {

using SK = SurfaceKind;

// Per face: the leader of its group, or -1 for a face not `eligible`. In decreasing order of
// points, each face joins the leader it is nearest to (by `gap(face, leader)`, near under 1) or
// leads a group of its own. Every member is near its own leader: a chain of near pairs (radii
// 4.0, 4.6, 5.2, ...) does not relate faces far apart, as a union of the near pairs would.
template <class Eligible, class Gap>
std::vector<int> leaders(const std::vector<std::size_t>& points, const Eligible& eligible,
                         const Gap& gap) {
  const int n = static_cast<int>(points.size());
  std::vector<int> order(n), out(n, -1), heads;
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&points](int a, int b) { return points[a] > points[b]; });
  for (int i : order) {
    if (!eligible(i)) continue;
    double nearest = 1;
    for (int h : heads)
      if (const double g = gap(i, h); g < nearest) {
        nearest = g;
        out[i] = h;
      }
    if (out[i] < 0) heads.push_back(out[i] = i);
  }
  return out;
}

class Detector {
 public:
  Detector(const Problem& pb, const std::vector<std::size_t>& points, const Tolerances& tol)
      : pb_(&pb), x0_(pb.start()), points_(points), tol_(tol), n_(pb.faces()) {}

  Detected take() { return std::move(out_); }

  // Parallel classes (stars on their largest members) and perpendicular class roots. Unlike
  // offsets and radii, directions chain: a class holds every direction a path of near-parallel
  // pairs reaches, so that two axes of different classes are never nearly parallel.
  void parallel_and_perpendicular() {
    UnionFind par(n_);
    for (int a = 0; a < n_; ++a)
      for (int b = a + 1; b < n_; ++b)
        if (pb_->has_dir(a) && pb_->has_dir(b) && dir(a).cross(dir(b)).norm() < tol_.sin_angle)
          par.join(a, b);
    std::vector<int> best(n_, -1);
    for (int i = 0; i < n_; ++i)
      if (pb_->has_dir(i) && (best[par.find(i)] < 0 || points_[i] > points_[best[par.find(i)]]))
        best[par.find(i)] = i;
    class_root_.assign(n_, -1);
    for (int i = 0; i < n_; ++i)
      if (pb_->has_dir(i)) class_root_[i] = best[par.find(i)];
    for (int i = 0; i < n_; ++i)
      if (pb_->has_dir(i) && class_root_[i] != i)
        add(RelationKind::kParallel, class_root_[i], i, parallel_g(class_root_[i], i));
    std::vector<int> roots;
    for (int i = 0; i < n_; ++i)
      if (pb_->has_dir(i) && class_root_[i] == i) roots.push_back(i);
    for (std::size_t p = 0; p < roots.size(); ++p)
      for (std::size_t q = p + 1; q < roots.size(); ++q) {
        const int a = roots[p], b = roots[q];
        if (std::abs(dir(a).dot(dir(b))) < tol_.sin_angle)
          add(RelationKind::kPerpendicular, a, b, [pb = pb_, a, b](const VectorXd& x) {
            return VectorXd::Constant(1, pb->dir(x, a).dot(pb->dir(x, b)));
          });
      }
  }

  // Coplanar planes (same sense) and coaxial axes within a parallel class.
  void coplanar_and_coaxial() {
    const auto gap = [this](int a, int b) {
      constexpr double kFar = std::numeric_limits<double>::infinity();
      if (class_root_[a] != class_root_[b]) return kFar;
      if (is(a, SK::kPlane) && is(b, SK::kPlane))
        return dir(a).dot(dir(b)) > 0
                   ? std::abs(pb_->offset(x0_, a) - pb_->offset(x0_, b)) / tol_.distance
                   : kFar;
      if (!pb_->is_axial(a) || !pb_->is_axial(b)) return kFar;
      // Slack of 5% of the smaller radius among them (not a cone's: it has an angle).
      double rmin = std::numeric_limits<double>::infinity();
      for (int i : {a, b})
        if (!is(i, SK::kCone)) rmin = std::min(rmin, axial_radius(i));
      const double slack = std::isfinite(rmin) ? 0.05 * rmin : 0;
      return axis_line_distance(a, b) / (tol_.distance + slack);
    };
    const std::vector<int> root = leaders(
        points_, [this](int i) { return pb_->has_dir(i); }, gap);
    for (int i = 0; i < n_; ++i) {
      const int r = root[i];
      if (r < 0 || r == i) continue;
      if (is(i, SK::kPlane))
        add(RelationKind::kCoplanar, r, i, [pb = pb_, r, i](const VectorXd& x) {
          return VectorXd::Constant(1, pb->offset(x, i) - pb->offset(x, r));
        });
      else
        add(RelationKind::kCoaxial, r, i, axis_distance_g(r, i));
    }
  }

  // Equal radii of cylinders, concentric spheres.
  void equal_radius_and_concentric() {
    for (int a = 0; a < n_; ++a)
      for (int b = a + 1; b < n_; ++b) {
        if (is(a, SK::kSphere) && is(b, SK::kSphere) && (pos(a) - pos(b)).norm() < tol_.distance)
          add(RelationKind::kConcentric, a, b, [pb = pb_, a, b](const VectorXd& x) -> VectorXd {
            return pb->pos(x, a) - pb->pos(x, b);
          });
      }
    const std::vector<int> root = leaders(
        points_, [this](int i) { return is(i, SK::kCylinder); },
        [this](int a, int b) { return std::abs(radius(a) - radius(b)) / tol_.distance; });
    for (int i = 0; i < n_; ++i) {
      const int r = root[i];
      if (r >= 0 && r != i)
        add(RelationKind::kEqualRadius, r, i, [pb = pb_, r, i](const VectorXd& x) {
          return VectorXd::Constant(1, pb->radius(x, i) - pb->radius(x, r));
        });
    }
  }

  // Axes that cross within the tolerance, where the faces are, cross exactly: two equal cylinders
  // whose axes miss by a hair meet in a nearly singular curve that defeats the surface
  // intersection (a pipe tee). Axes that would cross far from either face (two bores of a plate
  // whose fits lean a few degrees apart) are no relation.
  void intersecting_axes() {
    for (int a = 0; a < n_; ++a)
      for (int b = a + 1; b < n_; ++b) {
        if (!pb_->is_axial(a) || !pb_->is_axial(b) || class_root_[a] == class_root_[b]) continue;
        const Vec3 n = dir(a).cross(dir(b));
        if (std::abs((pos(b) - pos(a)).dot(n.normalized())) >= tol_.distance) continue;
        if (!crossing_on_faces(a, b)) continue;
        add(RelationKind::kIntersectingAxes, a, b, [pb = pb_, a, b](const VectorXd& x) {
          const Vec3 n = pb->dir(x, a).cross(pb->dir(x, b)).normalized();
          return VectorXd::Constant(1, (pb->pos(x, b) - pb->pos(x, a)).dot(n));
        });
      }
  }

  // Tangency between touching faces, by the kinds of the pair (the lower kind first).
  void tangency(const std::vector<std::pair<int, int>>& adjacent) {
    using Test = std::optional<ConstraintFn> (Detector::*)(int, int) const;
    struct Case {
      SK a, b;
      Test test;
    };
    static const Case kCases[] = {
        {SK::kPlane, SK::kCylinder, &Detector::plane_round},
        {SK::kPlane, SK::kSphere, &Detector::plane_round},
        {SK::kPlane, SK::kTorus, &Detector::plane_round},
        {SK::kCylinder, SK::kCylinder, &Detector::cylinder_cylinder},
        {SK::kSphere, SK::kCylinder, &Detector::sphere_cylinder},
        {SK::kCylinder, SK::kTorus, &Detector::cylinder_torus},
        {SK::kPlane, SK::kCone, &Detector::plane_cone},
    };
    for (auto [a, b] : adjacent) {
      if (a < 0 || b < 0 || a >= n_ || b >= n_ || a == b) continue;
      if (pb_->kind(a) > pb_->kind(b)) std::swap(a, b);
      for (const Case& c : kCases)
        if (c.a == pb_->kind(a) && c.b == pb_->kind(b)) {
          if (auto g = (this->*c.test)(a, b)) add(RelationKind::kTangent, a, b, std::move(*g));
          break;
        }
    }
  }

 private:
  Vec3 dir(int i) const { return pb_->dir(x0_, i); }
  Vec3 pos(int i) const { return pb_->pos(x0_, i); }
  double radius(int i) const { return pb_->radius(x0_, i); }
  bool is(int i, SK k) const { return pb_->kind(i) == k; }
  // The radius of an axial surface: a cylinder's, a torus's major radius.
  double axial_radius(int i) const {
    return is(i, SK::kTorus) ? pb_->major_radius(x0_, i) : radius(i);
  }
  // The radius that touches a plane: a cylinder's, a sphere's, a torus's tube.
  static double touching_radius(const Problem& pb, const VectorXd& x, int i) {
    return pb.kind(i) == SK::kTorus ? pb.minor_radius(x, i) : pb.radius(x, i);
  }
  // Whether the points where the axes of a and b pass closest lie along each face's points, give
  // or take the other face's distance from its axis (a branch ends on the main pipe's wall).
  bool crossing_on_faces(int a, int b) const {
    const Vec3 da = dir(a), db = dir(b), w = pos(a) - pos(b);
    const double c = da.dot(db), den = 1 - c * c, d = da.dot(w), e = db.dot(w);
    const double along_a = (c * e - d) / den, along_b = (e - c * d) / den;
    const auto [lo_a, hi_a, wide_a] = axial_extent(a);
    const auto [lo_b, hi_b, wide_b] = axial_extent(b);
    const double slack_a = wide_b + tol_.distance, slack_b = wide_a + tol_.distance;
    return along_a > lo_a - slack_a && along_a < hi_a + slack_a && along_b > lo_b - slack_b &&
           along_b < hi_b + slack_b;
  }

  // Face i's points along its axis from pos(i) (lowest, highest) and their largest distance
  // from the axis.
  std::tuple<double, double, double> axial_extent(int i) const {
    const Vec3 d = dir(i), p = pos(i);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, wide = 0;
    for (const Vec3& q : pb_->points(i)) {
      const double t = (q - p).dot(d);
      lo = std::min(lo, t), hi = std::max(hi, t);
      wide = std::max(wide, (q - p - t * d).norm());
    }
    return {lo, hi, wide};
  }

  double axis_line_distance(int a, int b) const {
    const Vec3 d = dir(a), w = pos(b) - pos(a);
    return (w - w.dot(d) * d).norm();
  }

  void add(RelationKind k, int a, int b, ConstraintFn g) {
    out_.relations.push_back({k, a, b});
    out_.constraints.push_back({std::move(g), {a, b}, static_cast<int>(out_.relations.size()) - 1});
  }

  // b's direction along a's (two equations: its components across a's).
  ConstraintFn parallel_g(int a, int b) const {
    Vec3 u0, v0;
    orthonormal_frame(dir(a), u0, v0);
    return [pb = pb_, a, b, u0](const VectorXd& x) {
      const Vec3 da = pb->dir(x, a), db = pb->dir(x, b);
      const Vec3 u = (u0 - u0.dot(da) * da).normalized(), v = da.cross(u);
      VectorXd g(2);
      g << db.dot(u), db.dot(v);
      return g;
    };
  }

  // b's axis point on a's axis line.
  ConstraintFn axis_distance_g(int a, int b) const {
    Vec3 u0, v0;
    orthonormal_frame(dir(a), u0, v0);
    return [pb = pb_, a, b, u0](const VectorXd& x) {
      const Vec3 da = pb->dir(x, a);
      const Vec3 u = (u0 - u0.dot(da) * da).normalized(), v = da.cross(u);
      const Vec3 w = pb->pos(x, b) - pb->pos(x, a);
      VectorXd g(2);
      g << w.dot(u), w.dot(v);
      return g;
    };
  }

  // A plane and a cylinder (axis in the plane's directions), sphere or torus (axis along the
  // normal): the height of b's centre or axis above the plane is the radius that touches it.
  std::optional<ConstraintFn> plane_round(int a, int b) const {
    const double h = dir(a).dot(pos(b)) - pb_->offset(x0_, a);
    const double r = touching_radius(*pb_, x0_, b);
    const double align = is(b, SK::kCylinder) ? std::abs(dir(a).dot(dir(b)))
                         : is(b, SK::kTorus)  ? dir(a).cross(dir(b)).norm()
                                              : 0;
    if (align > tol_.sin_angle || std::abs(std::abs(h) - r) > tol_.distance) return std::nullopt;
    const double s = h >= 0 ? 1 : -1;
    return [pb = pb_, a, b, s](const VectorXd& x) {
      return VectorXd::Constant(
          1, pb->dir(x, a).dot(pb->pos(x, b)) - pb->offset(x, a) - s * touching_radius(*pb, x, b));
    };
  }

  // Parallel cylinders whose axes are the sum (outside) or the difference (inside) of the radii
  // apart.
  std::optional<ConstraintFn> cylinder_cylinder(int a, int b) const {
    if (dir(a).cross(dir(b)).norm() > tol_.sin_angle) return std::nullopt;
    const double dist = axis_line_distance(a, b), ra = radius(a), rb = radius(b);
    const double s = std::abs(dist - (ra + rb)) < std::abs(dist - std::abs(ra - rb)) ? 1 : -1;
    if (std::abs(dist - std::abs(ra + s * rb)) > tol_.distance || dist < tol_.distance)
      return std::nullopt;
    const double sgn = ra >= rb ? 1 : -1;
    return [pb = pb_, a, b, s, sgn](const VectorXd& x) {
      const Vec3 d = pb->dir(x, a), w = pb->pos(x, b) - pb->pos(x, a);
      const double dist = (w - w.dot(d) * d).norm();
      const double ra = pb->radius(x, a), rb = pb->radius(x, b);
      return VectorXd::Constant(1, dist - (s > 0 ? ra + rb : sgn * (ra - rb)));
    };
  }

  // A sphere capping a cylinder: its centre on the axis, its radius the cylinder's.
  std::optional<ConstraintFn> sphere_cylinder(int a, int b) const {
    const Vec3 d = dir(b), w = pos(a) - pos(b);
    if ((w - w.dot(d) * d).norm() > tol_.distance ||
        std::abs(radius(a) - radius(b)) > tol_.distance)
      return std::nullopt;
    ConstraintFn on_axis = axis_distance_g(b, a);
    return [pb = pb_, a, b, on_axis](const VectorXd& x) {
      VectorXd g(3);
      g << on_axis(x), pb->radius(x, a) - pb->radius(x, b);
      return g;
    };
  }

  // A torus blending into a cylinder of its axis: major radius plus or minus tube radius is the
  // cylinder's radius.
  std::optional<ConstraintFn> cylinder_torus(int a, int b) const {
    if (dir(a).cross(dir(b)).norm() > tol_.sin_angle || axis_line_distance(a, b) > tol_.distance)
      return std::nullopt;
    const double rc = radius(a), big = pb_->major_radius(x0_, b), small = pb_->minor_radius(x0_, b);
    const double s = std::abs(big + small - rc) < std::abs(big - small - rc) ? 1 : -1;
    if (std::abs(big + s * small - rc) > tol_.distance) return std::nullopt;
    ConstraintFn par_g = parallel_g(a, b), on_axis = axis_distance_g(a, b);
    return [pb = pb_, a, b, s, par_g, on_axis](const VectorXd& x) {
      VectorXd g(5);
      g << par_g(x), on_axis(x),
          pb->major_radius(x, b) + s * pb->minor_radius(x, b) - pb->radius(x, a);
      return g;
    };
  }

  // A cone standing on a plane: its apex in the plane and its side along it.
  std::optional<ConstraintFn> plane_cone(int a, int b) const {
    const Vec3 n = dir(a), d = dir(b);
    const double h = n.dot(pos(b)) - pb_->offset(x0_, a);
    if (std::abs(h) > tol_.distance ||
        std::abs(std::abs(n.dot(d)) - std::sin(pb_->half_angle(x0_, b))) > tol_.sin_angle)
      return std::nullopt;
    const double s = n.dot(d) >= 0 ? 1 : -1;
    return [pb = pb_, a, b, s](const VectorXd& x) {
      const Vec3 n = pb->dir(x, a), d = pb->dir(x, b);
      VectorXd g(2);
      g << n.dot(pb->pos(x, b)) - pb->offset(x, a), s * n.dot(d) - std::sin(pb->half_angle(x, b));
      return g;
    };
  }

  const Problem* pb_;
  const VectorXd& x0_;
  const std::vector<std::size_t>& points_;
  Tolerances tol_;
  int n_;
  std::vector<int> class_root_;  // per face: the leader of its parallel class (-1: no direction)
  Detected out_;
};

}  // namespace

Detected detect_relations(const Problem& problem, const std::vector<std::size_t>& points,
                          const std::vector<std::pair<int, int>>& adjacent, const Tolerances& tol) {
  Detector d(problem, points, tol);
  d.parallel_and_perpendicular();
  d.coplanar_and_coaxial();
  d.equal_radius_and_concentric();
  d.intersecting_axes();
  d.tangency(adjacent);
  return d.take();
}

}  // namespace c2c::snap_detail
