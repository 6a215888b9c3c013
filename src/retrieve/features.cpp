#include "c2c/retrieve/features.h"

#include <cmath>
#include <numbers>

namespace c2c::retrieve {

namespace {

constexpr double kDeg = 180 / std::numbers::pi;

enum class AnchorKind { kPoint, kLine, kPlane };
struct Anchor {
  AnchorKind kind;
  Eigen::Vector3d p;  // a point of it
  Eigen::Vector3d d;  // line direction or plane normal (unit)
};

Anchor anchor(const Surface& s) {
  return std::visit(
      [](const auto& x) -> Anchor {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Plane>)
          return {AnchorKind::kPlane, x.point, x.normal};
        else if constexpr (std::is_same_v<T, Cylinder>)
          return {AnchorKind::kLine, x.axis_point, x.axis_dir};
        else if constexpr (std::is_same_v<T, Sphere>)
          return {AnchorKind::kPoint, x.center, Eigen::Vector3d::Zero()};
        else if constexpr (std::is_same_v<T, Cone>)
          return {AnchorKind::kPoint, x.apex, x.axis_dir};
        else if constexpr (std::is_same_v<T, Torus>)
          return {AnchorKind::kPoint, x.center, x.axis_dir};
        else  // a free-form face: its base plane's origin
          return {AnchorKind::kPoint, x.origin, Eigen::Vector3d::Zero()};
      },
      s);
}

double point_line(const Eigen::Vector3d& p, const Anchor& l) {
  const Eigen::Vector3d v = p - l.p;
  return (v - v.dot(l.d) * l.d).norm();
}

const double kParallel = std::sin(1.0 / kDeg);

}  // namespace

std::optional<Eigen::Vector3d> direction(const Surface& s) {
  return std::visit(
      [](const auto& x) -> std::optional<Eigen::Vector3d> {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Plane>)
          return x.normal;
        else if constexpr (std::is_same_v<T, Sphere> || std::is_same_v<T, BSpline>)
          return std::nullopt;
        else
          return x.axis_dir;
      },
      s);
}

bool direction_signed(const Surface& s) {
  return std::holds_alternative<Plane>(s) || std::holds_alternative<Cone>(s);
}

std::optional<double> angle_between(const Surface& a, const Surface& b) {
  const auto da = direction(a), db = direction(b);
  if (!da || !db) return std::nullopt;
  double c = std::clamp(da->dot(*db), -1.0, 1.0);
  if (!direction_signed(a) || !direction_signed(b)) c = std::abs(c);
  return std::acos(c) * kDeg;
}

double anchor_distance(const Surface& sa, const Surface& sb) {
  Anchor a = anchor(sa), b = anchor(sb);
  if (static_cast<int>(a.kind) > static_cast<int>(b.kind)) std::swap(a, b);  // point < line < plane
  switch (a.kind) {
    case AnchorKind::kPoint:
      if (b.kind == AnchorKind::kPoint) return (a.p - b.p).norm();
      if (b.kind == AnchorKind::kLine) return point_line(a.p, b);
      return std::abs(b.d.dot(a.p - b.p));
    case AnchorKind::kLine:
      if (b.kind == AnchorKind::kLine) {
        const Eigen::Vector3d c = a.d.cross(b.d);
        if (c.norm() < kParallel) return point_line(b.p, a);
        return std::abs((b.p - a.p).dot(c)) / c.norm();
      }
      return std::abs(a.d.dot(b.d)) < kParallel ? std::abs(b.d.dot(a.p - b.p)) : 0.0;
    case AnchorKind::kPlane:
      return a.d.cross(b.d).norm() < kParallel ? std::abs(b.d.dot(a.p - b.p)) : 0.0;
  }
  return 0;
}

bool same_size(const Surface& a, const Surface& b, double tol, double angle_tol_deg) {
  if (a.index() != b.index()) return false;
  return std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        const T& y = std::get<T>(b);
        if constexpr (std::is_same_v<T, Plane>)
          return true;
        else if constexpr (std::is_same_v<T, Cone>)
          return std::abs(x.half_angle - y.half_angle) * kDeg < angle_tol_deg;
        else if constexpr (std::is_same_v<T, Torus>)
          return std::abs(x.major_radius - y.major_radius) < tol &&
                 std::abs(x.minor_radius - y.minor_radius) < tol;
        else if constexpr (std::is_same_v<T, BSpline>)
          return false;  // free-form faces have no size to compare
        else
          return std::abs(x.radius - y.radius) < tol;
      },
      a);
}

Surface transformed(const Surface& s, const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  return std::visit(
      [&](const auto& x) -> Surface {
        using T_ = std::decay_t<decltype(x)>;
        T_ y = x;
        if constexpr (std::is_same_v<T_, Plane>) {
          y.point = T * x.point;
          y.normal = R * x.normal;
        } else if constexpr (std::is_same_v<T_, Sphere>) {
          y.center = T * x.center;
        } else if constexpr (std::is_same_v<T_, Cylinder>) {
          y.axis_point = T * x.axis_point;
          y.axis_dir = R * x.axis_dir;
        } else if constexpr (std::is_same_v<T_, Cone>) {
          y.apex = T * x.apex;
          y.axis_dir = R * x.axis_dir;
        } else if constexpr (std::is_same_v<T_, Torus>) {
          y.center = T * x.center;
          y.axis_dir = R * x.axis_dir;
        } else {  // rigid: the heights over the moved base plane stay
          y.origin = T * x.origin;
          y.u_axis = R * x.u_axis;
          y.v_axis = R * x.v_axis;
        }
        return y;
      },
      s);
}

}  // namespace c2c::retrieve
