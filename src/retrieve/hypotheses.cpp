#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <optional>

#include "matching.h"

namespace c2c::retrieve::detail {

namespace {

double feature_size(const Surface& s) {
  return std::visit(
      [](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Plane> || std::is_same_v<T, Cone> ||
                      std::is_same_v<T, BSpline>)
          return 0.0;
        else if constexpr (std::is_same_v<T, Torus>)
          return x.major_radius;
        else
          return x.radius;
      },
      s);
}

// Directions agree under R (with sense where both surfaces have one).
bool aligned(const Surface& scan, const Surface& model, const Eigen::Matrix3d& R,
             double angle_tol) {
  const auto ds = direction(scan), dm = direction(model);
  if (!ds || !dm) return !ds && !dm;
  double c = ds->dot(R * *dm);
  if (!direction_signed(scan) || !direction_signed(model)) c = std::abs(c);
  return c > std::cos(angle_tol / kDeg);
}

// Rows of the linear system in t that put the model surface, rotated by R, onto the scan's.
void add_constraints(const Surface& scan, const Surface& model, const Eigen::Matrix3d& R,
                     std::vector<V>& rows, std::vector<double>& rhs) {
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, Plane>) {
          const Plane& s = std::get<Plane>(scan);
          const V n = R * m.normal;
          rows.push_back(n);
          rhs.push_back(n.dot(s.point - R * m.point));
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          const Cylinder& s = std::get<Cylinder>(scan);
          V u, v;
          orthonormal_frame(R * m.axis_dir, u, v);
          const V d = s.axis_point - R * m.axis_point;
          rows.push_back(u), rhs.push_back(u.dot(d));
          rows.push_back(v), rhs.push_back(v.dot(d));
        } else if constexpr (!std::is_same_v<T, BSpline>) {  // a free-form face pins nothing
          V ps, pm;
          if constexpr (std::is_same_v<T, Sphere>)
            ps = std::get<Sphere>(scan).center, pm = m.center;
          else if constexpr (std::is_same_v<T, Cone>)
            ps = std::get<Cone>(scan).apex, pm = m.apex;
          else
            ps = std::get<Torus>(scan).center, pm = m.center;
          const V d = ps - R * pm;
          for (int k = 0; k < 3; ++k) rows.push_back(V::Unit(k)), rhs.push_back(d[k]);
        }
      },
      model);
}

// Least-squares t; directions the rows leave free take `fallback`'s component. Returns the
// number of free directions.
int solve_translation(const std::vector<V>& rows, const std::vector<double>& rhs, const V& fallback,
                      V& t, Eigen::Matrix3Xd* free_basis = nullptr) {
  Eigen::MatrixXd A(rows.size(), 3);
  Eigen::VectorXd b(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) A.row(i) = rows[i].transpose(), b[i] = rhs[i];
  t = fallback;
  if (rows.empty()) {
    if (free_basis) *free_basis = Eigen::Matrix3d::Identity();
    return 3;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  int rank = 0;
  V solution = V::Zero();
  for (int i = 0; i < sv.size(); ++i) {
    if (sv[i] < 0.05 * std::max(1.0, sv[0])) break;
    solution += svd.matrixV().col(i) * (svd.matrixU().col(i).dot(b) / sv[i]);
    ++rank;
  }
  for (int i = rank; i < 3; ++i) {
    const V v = svd.matrixV().col(i);
    solution += v * v.dot(fallback);
  }
  t = solution;
  if (free_basis) *free_basis = svd.matrixV().rightCols(3 - rank);
  return 3 - rank;
}

// Rotation taking model directions (m1, m2) onto scan directions (s1, s2), least squares.
std::optional<Eigen::Matrix3d> rotation_from(const V& m1, const V& m2, const V& s1, const V& s2) {
  const V mc = m1.cross(m2), sc = s1.cross(s2);
  if (mc.norm() < 0.1 || sc.norm() < 0.1) return std::nullopt;
  Eigen::Matrix3d H =
      m1 * s1.transpose() + m2 * s2.transpose() + mc.normalized() * sc.normalized().transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
  return svd.matrixV() * D * svd.matrixU().transpose();
}

Eigen::Matrix3d rotation_onto(const V& from, const V& to) {
  return Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix();
}

// Completes a hypothesis from a rotation and seed correspondences: translation from them, then
// every scan feature that some model feature explains under the pose joins, and t is re-solved.
Hypothesis complete(const Context& c, const Prepared& pm, const Eigen::Matrix3d& R,
                    const std::vector<std::pair<int, int>>& seeds) {
  const auto& mf = pm.model->features;
  // Directions the correspondences leave free: put the centres of scan and model together.
  const V fallback = c.scan_centroid - R * pm.centroid;
  std::vector<V> rows;
  std::vector<double> rhs;
  for (const auto& [s, m] : seeds)
    add_constraints(c.q.features[s].surface, mf[m].surface, R, rows, rhs);
  V t;
  Eigen::Matrix3Xd free;
  solve_translation(rows, rhs, fallback, t, &free);
  Hypothesis h;
  h.pairs = seeds;
  // Every other scan surface joins the model surface that, with the translation still free
  // where it is free, lands closest to it; each one added fixes more of t.
  for (int s : c.scan_features) {
    if (std::any_of(seeds.begin(), seeds.end(), [s](const auto& p) { return p.first == s; }))
      continue;
    int best = -1;
    double best_d = pm.distance_tol;
    for (int m = 0; m < pm.features; ++m) {
      if (!compatible(c.q.features[s], mf[m], pm, c.opt.angle_tol_deg) ||
          !aligned(c.q.features[s].surface, mf[m].surface, R, 2 * c.opt.angle_tol_deg))
        continue;
      std::vector<V> cr;
      std::vector<double> cb;
      add_constraints(c.q.features[s].surface, mf[m].surface, R, cr, cb);
      Eigen::MatrixXd A(cr.size(), 3);
      Eigen::VectorXd e(cr.size());
      for (std::size_t i = 0; i < cr.size(); ++i)
        A.row(i) = cr[i].transpose(), e[i] = cr[i].dot(t) - cb[i];
      if (free.cols() > 0) {
        const Eigen::MatrixXd AN = A * free;
        e -= AN * AN.completeOrthogonalDecomposition().solve(e);
      }
      const double d = e.norm() / std::sqrt(static_cast<double>(cr.size()));
      if (d < best_d) best_d = d, best = m;
    }
    if (best < 0) continue;
    h.pairs.push_back({s, best});
    add_constraints(c.q.features[s].surface, mf[best].surface, R, rows, rhs);
    solve_translation(rows, rhs, fallback, t, &free);
  }
  h.free_directions = solve_translation(rows, rhs, fallback, t);
  h.pose.linear() = R;
  h.pose.translation() = t;
  // The cheap score: scan weight whose surface lands on its partner.
  double explained = 0;
  std::vector<std::pair<int, int>> kept;
  for (const auto& [s, m] : h.pairs)
    if (anchor_distance(transformed(mf[m].surface, h.pose), c.q.features[s].surface) <
        pm.distance_tol) {
      explained += c.q.features[s].weight;
      kept.push_back({s, m});
    }
  h.pairs = kept;
  h.cheap = explained / std::max(c.scan_weight, 1e-12);
  return h;
}

}  // namespace

bool compatible(const Feature& scan, const Feature& model, const Prepared& pm, double angle_tol) {
  const double tol =
      pm.size_tol + 0.03 * std::max(feature_size(scan.surface), feature_size(model.surface));
  if (!same_size(scan.surface, model.surface, tol, angle_tol)) return false;
  return scan.area <= 0 ||
         scan.area <= 1.5 * model.weight + 4 * pm.size_tol * std::sqrt(model.weight);
}

std::vector<Hypothesis> hypotheses(const Context& c, const Prepared& pm) {
  const auto& sf = c.q.features;
  const auto& mf = pm.model->features;
  std::vector<Hypothesis> out;
  const double tol = c.opt.angle_tol_deg;
  std::vector<int> with_dir;
  for (int s : c.scan_features)
    if (direction(sf[s].surface)) with_dir.push_back(s);
  for (std::size_t x = 0; x < with_dir.size(); ++x)
    for (std::size_t y = x + 1; y < with_dir.size(); ++y) {
      const int i = with_dir[x], j = with_dir[y];
      const V di = *direction(sf[i].surface), dj = *direction(sf[j].surface);
      if (di.cross(dj).norm() < std::sin(15 / kDeg)) continue;
      const double dist = anchor_distance(sf[i].surface, sf[j].surface);
      for (int a = 0; a < pm.features; ++a) {
        if (!compatible(sf[i], mf[a], pm, tol)) continue;
        for (int b = 0; b < pm.features; ++b) {
          if (a == b || !compatible(sf[j], mf[b], pm, tol)) continue;
          if (std::abs(anchor_distance(mf[a].surface, mf[b].surface) - dist) > pm.distance_tol)
            continue;
          const V ma = *direction(mf[a].surface), mb = *direction(mf[b].surface);
          for (int sa : {1, -1}) {
            if (sa < 0 && direction_signed(sf[i].surface) && direction_signed(mf[a].surface))
              continue;
            for (int sb : {1, -1}) {
              if (sb < 0 && direction_signed(sf[j].surface) && direction_signed(mf[b].surface))
                continue;
              if (std::abs(std::acos(std::clamp(di.dot(dj), -1.0, 1.0)) -
                           std::acos(std::clamp(sa * sb * ma.dot(mb), -1.0, 1.0))) *
                      kDeg >
                  tol)
                continue;
              const auto R = rotation_from(sa * ma, sb * mb, di, dj);
              if (R) out.push_back(complete(c, pm, *R, {{i, a}, {j, b}}));
            }
          }
        }
      }
    }
  if (!out.empty()) return out;
  // One direction seen: seeded by the largest surface that has a partner (the others join in
  // complete()), rotation about the direction sampled.
  for (int i : with_dir) {
    if (!out.empty()) break;
    const V di = *direction(sf[i].surface);
    V u, v;
    orthonormal_frame(di, u, v);
    for (int a = 0; a < pm.features; ++a) {
      if (!compatible(sf[i], mf[a], pm, tol)) continue;
      for (int sa : {1, -1}) {
        if (sa < 0 && direction_signed(sf[i].surface) && direction_signed(mf[a].surface)) continue;
        const Eigen::Matrix3d R0 = rotation_onto(sa * *direction(mf[a].surface), di);
        for (int step = 0; step < 36; ++step) {
          const Eigen::Matrix3d R = Eigen::AngleAxisd(step * 10 / kDeg, di).toRotationMatrix() * R0;
          out.push_back(complete(c, pm, R, {{i, a}}));
        }
      }
    }
  }
  if (!out.empty()) return out;
  for (int i : c.scan_features)
    for (int a = 0; a < pm.features; ++a)
      if (compatible(sf[i], mf[a], pm, tol))
        out.push_back(complete(c, pm, Eigen::Matrix3d::Identity(), {{i, a}}));
  return out;
}

}  // namespace c2c::retrieve::detail
