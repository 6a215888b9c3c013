#include "c2c/retrieve/search.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "c2c/neigh/knn_index.h"

namespace c2c::retrieve {

namespace {

constexpr double kDeg = 180 / std::numbers::pi;
using V = Eigen::Vector3d;
using Pose = Eigen::Isometry3d;

// A model prepared for one query: its sample as a k-d tree, the tolerances at its scale.
// (Not movable in effect: the k-d tree refers to `samples`. Filled in place by prepare().)
struct Prepared {
  const IndexedModel* model = nullptr;
  std::vector<V> samples, normals;
  std::unique_ptr<KnnIndex> tree;
  V centroid = V::Zero();
  double size_tol = 0, distance_tol = 0, inlier = 0, sample_spacing = 0;
  int features = 0;  // the largest ones used
};

double feature_size(const Surface& s) {
  return std::visit(
      [](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Plane> || std::is_same_v<T, Cone>)
          return 0.0;
        else if constexpr (std::is_same_v<T, Torus>)
          return x.major_radius;
        else
          return x.radius;
      },
      s);
}

// Same kind and size, and no more of it seen than the model has (planes: the area the points
// covered, with slack for noise and the cells along its outline).
bool compatible(const Feature& scan, const Feature& model, const Prepared& pm, double angle_tol) {
  const double tol =
      pm.size_tol + 0.03 * std::max(feature_size(scan.surface), feature_size(model.surface));
  if (!same_size(scan.surface, model.surface, tol, angle_tol)) return false;
  return scan.area <= 0 ||
         scan.area <= 1.5 * model.weight + 4 * pm.size_tol * std::sqrt(model.weight);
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
        } else {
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

struct Hypothesis {
  Pose pose = Pose::Identity();
  double cheap = 0;  // weight share of scan features the pose explains
  int free_directions = 0;
  std::vector<std::pair<int, int>> pairs;  // (scan feature, model feature)
  double score = 0, coverage = 0, model_coverage = 0, rms = 0;
  std::vector<float> distances;  // of every verifying point to the model, capped at Context::cap
};

struct Context {
  const Query& q;
  const SearchOptions& opt;
  std::vector<int> scan_features;  // indices into q.features, largest first
  double scan_weight = 0;
  std::vector<int> subsample, coarse;  // scan points that verify (fine, coarse)
  V scan_centroid = V::Zero();
  // With a known sensor: the fine subsample's rays (unit directions from the sensor) to tell
  // which model surface the scanner should have seen.
  std::vector<V> ray_dirs;
  std::unique_ptr<KnnIndex> rays;  // over ray_dirs
  double ray_spacing = 0;          // typical angle between neighbouring rays (radians)
  // Where a verifying point's distance stops counting: the same for every model, so that two
  // models' distances compare point by point.
  double cap = 0;
};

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

// Scan points (model frame) near the model surface, and the share of the touched model
// surfaces (facing the scanner) the scan covers.
void verify(const Context& c, const Prepared& pm, const std::vector<int>& points, Hypothesis& h,
            bool scan_side_only = false) {
  const Pose G = h.pose.inverse();
  std::vector<Neighbor> nn;
  std::vector<V> inliers;
  std::vector<int> touched(pm.model->features.size(), 0);
  double sq = 0;
  h.distances.clear();
  for (int i : points) {
    const V q = G * c.q.points[i];
    pm.tree->nearest(q, 1, nn);
    const int s = nn[0].id;
    const double along = std::sqrt(nn[0].squared_distance);
    // Distance to the sample's tangent plane, but no closer than the sample itself allows
    // beyond a typical gap between samples (a plane does not go on across a hole).
    const double d =
        std::max(std::abs(pm.normals[s].dot(q - pm.samples[s])), along - pm.sample_spacing);
    const bool facing =
        c.q.normals.empty() || (G.linear() * c.q.normals[i]).dot(pm.normals[s]) >= 0.3;
    h.distances.push_back(static_cast<float>(facing ? std::min(d, c.cap) : c.cap));
    if (d > pm.inlier || !facing) continue;
    inliers.push_back(q);
    sq += d * d;
    const int f = pm.model->sample_feature[s];
    if (f >= 0) ++touched[f];
  }
  h.coverage = static_cast<double>(inliers.size()) / std::max<std::size_t>(1, points.size());
  h.rms = inliers.empty() ? 0 : std::sqrt(sq / inliers.size());
  h.model_coverage = 0;
  h.score = 0;
  if (inliers.empty() || scan_side_only) return;
  const std::size_t min_touch = std::max<std::size_t>(3, inliers.size() / 100);
  const double spacing =
      c.q.spacing * std::sqrt(static_cast<double>(c.q.points.size()) / points.size());
  const double r = std::max(2.5 * spacing, pm.inlier);
  std::size_t seen = 0, covered = 0;
  if (c.rays) {
    // The model surface the scanner faced: a sample is covered when the scan point on its ray
    // is at it, hidden when that point is in front of it, and missed when the ray went
    // through it or (on a surface the scan touches) when no ray came near.
    const V sensor = *c.q.sensor;
    const double fine_spacing =
        c.q.spacing * std::sqrt(static_cast<double>(c.q.points.size()) / c.subsample.size());
    const double r_fine = std::max(2.5 * fine_spacing, pm.inlier);
    for (std::size_t k = 0; k < pm.samples.size(); ++k) {
      const int f = pm.model->sample_feature[k];
      if (f < 0) continue;
      const V x = h.pose * pm.samples[k];
      const V ray = x - sensor;
      const double depth = ray.norm();
      if ((h.pose.linear() * pm.normals[k]).dot(ray) >= 0) continue;  // faces away
      c.rays->nearest(ray / depth, 1, nn);
      const bool near_ray = std::sqrt(nn[0].squared_distance) < 2.5 * c.ray_spacing;
      const bool is_touched = static_cast<std::size_t>(touched[f]) >= min_touch;
      if (!near_ray) {
        if (is_touched) ++seen;
        continue;
      }
      const V& hit = c.q.points[c.subsample[nn[0].id]];
      if ((hit - x).norm() < r_fine) {
        ++seen, ++covered;
      } else if ((hit - sensor).norm() > depth) {
        ++seen;  // the scanner saw through where the model has surface
      }
    }
  } else {
    const KnnIndex scan_tree(inliers);
    for (std::size_t k = 0; k < pm.samples.size(); ++k) {
      const int f = pm.model->sample_feature[k];
      if (f < 0 || static_cast<std::size_t>(touched[f]) < min_touch) continue;
      ++seen;
      scan_tree.nearest(pm.samples[k], 1, nn);
      covered += nn[0].squared_distance < r * r;
    }
  }
  h.model_coverage = seen ? static_cast<double>(covered) / seen : 0;
  h.score = h.coverage + h.model_coverage > 0
                ? 2 * h.coverage * h.model_coverage / (h.coverage + h.model_coverage)
                : 0;
}

// Point-to-plane ICP on the scan points near the model (model frame), damped for directions
// the surfaces leave free.
void refine(const Context& c, const Prepared& pm, Hypothesis& h) {
  Pose G = h.pose.inverse();
  std::vector<Neighbor> nn;
  for (int it = 0; it < 12; ++it) {
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    int used = 0;
    for (int i : c.subsample) {
      const V q = G * c.q.points[i];
      pm.tree->nearest(q, 1, nn);
      const int s = nn[0].id;
      if (nn[0].squared_distance >
          4 * pm.inlier * pm.inlier + 4 * pm.sample_spacing * pm.sample_spacing)
        continue;
      if (!c.q.normals.empty() && (G.linear() * c.q.normals[i]).dot(pm.normals[s]) < 0.3) continue;
      const V& n = pm.normals[s];
      const double r = n.dot(q - pm.samples[s]);
      if (std::abs(r) > 2 * pm.inlier) continue;
      Eigen::Matrix<double, 6, 1> J;
      J << q.cross(n), n;
      A += J * J.transpose();
      b -= J * r;
      ++used;
    }
    if (used < 6) return;
    A.diagonal().array() += 1e-6 * A.trace() / 6 + 1e-12;
    const Eigen::Matrix<double, 6, 1> x = A.ldlt().solve(b);
    const V w = x.head<3>();
    Pose step = Pose::Identity();
    if (w.norm() > 0)
      step.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    step.translation() = x.tail<3>();
    G = step * G;
    if (w.norm() < 1e-7 && x.tail<3>().norm() < 1e-7 * pm.model->diagonal) break;
  }
  h.pose = G.inverse();
}

// Angle between two poses' rotations (degrees) and distance they put the model centre apart;
// for an axisymmetric model only the axis direction counts.
std::pair<double, double> pose_difference(const Prepared& pm, const Pose& a, const Pose& b) {
  if (pm.model->spherical)
    return {0.0, (a * pm.model->axis_point - b * pm.model->axis_point).norm()};
  const double moved = (a * pm.centroid - b * pm.centroid).norm();
  if (pm.model->axisymmetric) {
    const double c =
        std::abs((a.linear() * pm.model->axis_dir).dot(b.linear() * pm.model->axis_dir));
    return {std::acos(std::clamp(c, -1.0, 1.0)) * kDeg, moved};
  }
  const Eigen::AngleAxisd d(a.linear().transpose() * b.linear());
  return {std::abs(d.angle()) * kDeg, moved};
}

// The model and its tolerances at its scale: all the prefilter needs.
void set_tolerances(Prepared& p, const IndexedModel& m, const Query& q, const SearchOptions& opt) {
  p.model = &m;
  p.size_tol = 3 * q.noise + 0.002 * m.diagonal;
  p.distance_tol = 3 * q.noise + 0.01 * m.diagonal;
  p.inlier = 3 * q.noise + 0.003 * m.diagonal;
  p.sample_spacing = std::sqrt(m.area / std::max<std::size_t>(1, m.samples.size()));
  p.features = std::min<int>(opt.model_features, static_cast<int>(m.features.size()));
}

// ... and its surface sample as a k-d tree, for hypotheses and verification.
void prepare(Prepared& p, const IndexedModel& m, const Query& q, const SearchOptions& opt) {
  set_tolerances(p, m, q, opt);
  for (std::size_t i = 0; i < m.samples.size(); ++i) {
    p.samples.push_back(m.samples[i].cast<double>());
    p.normals.push_back(m.sample_normals[i].cast<double>().normalized());
    p.centroid += p.samples.back();
  }
  if (!p.samples.empty()) p.centroid /= static_cast<double>(p.samples.size());
  p.tree = std::make_unique<KnnIndex>(p.samples);
}

// Cheap invariants: the share of the scan's surface weight some model surface of that kind and
// size explains, times how many of the scan's pairwise angles and distances the model has.
double prefilter(const Context& c, const Prepared& pm, double scan_extent) {
  const IndexedModel& m = *pm.model;
  if (scan_extent > 1.05 * m.diagonal + 3 * c.q.noise) return 0;
  double explained = 0;
  for (int s : c.scan_features) {
    bool any = false;
    for (int f = 0; f < pm.features && !any; ++f)
      any = compatible(c.q.features[s], m.features[f], pm, c.opt.angle_tol_deg);
    if (any) explained += c.q.features[s].weight;
  }
  explained /= std::max(c.scan_weight, 1e-12);
  if (explained < 0.6) return 0;
  std::vector<std::vector<const Relation*>> rel(pm.features,
                                                std::vector<const Relation*>(pm.features, nullptr));
  for (const Relation& r : m.relations)
    if (r.a < pm.features && r.b < pm.features) rel[r.a][r.b] = rel[r.b][r.a] = &r;
  int pairs = 0, found = 0;
  const int n = std::min<int>(6, static_cast<int>(c.scan_features.size()));
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Feature& fi = c.q.features[c.scan_features[i]];
      const Feature& fj = c.q.features[c.scan_features[j]];
      const Surface& si = fi.surface;
      const Surface& sj = fj.surface;
      const auto angle = angle_between(si, sj);
      const double dist = anchor_distance(si, sj);
      ++pairs;
      bool hit = false;
      for (int a = 0; a < pm.features && !hit; ++a) {
        if (!compatible(fi, m.features[a], pm, c.opt.angle_tol_deg)) continue;
        for (int b = 0; b < pm.features && !hit; ++b) {
          if (a == b || !rel[a][b] || !compatible(fj, m.features[b], pm, c.opt.angle_tol_deg))
            continue;
          const Relation& r = *rel[a][b];
          const bool angle_ok =
              !angle ? r.angle_deg < 0
                     : r.angle_deg >= 0 && std::abs(*angle - r.angle_deg) < 2 * c.opt.angle_tol_deg;
          hit = angle_ok && std::abs(dist - r.distance) < pm.distance_tol;
        }
      }
      found += hit;
    }
  return explained * (pairs ? 0.5 + 0.5 * found / pairs : 1.0);
}

// Pose hypotheses for one model: pairs of non-parallel scan directions matched to model pairs
// with the same angle and anchor distance; failing those, one direction (rotation about it
// sampled every 10 degrees); failing that (spheres only), the identity rotation.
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

// A model's best pose, with the distances of the verifying points to it.
struct Candidate {
  Match match;
  std::vector<float> distances;
};

Candidate best_match(const Context& c, const Prepared& pm) {
  std::vector<Hypothesis> hyps = hypotheses(c, pm);
  Candidate result;
  Match& m = result.match;
  m.path = pm.model->path;
  if (hyps.empty()) return result;
  // One hypothesis per distinct pose (many seed pairs give the same one), the most plausible.
  std::stable_sort(hyps.begin(), hyps.end(),
                   [](const Hypothesis& a, const Hypothesis& b) { return a.cheap > b.cheap; });
  std::vector<Hypothesis> distinct;
  for (Hypothesis& h : hyps) {
    bool seen = false;
    for (const Hypothesis& d : distinct) {
      const auto [deg, dist] = pose_difference(pm, d.pose, h.pose);
      if (deg < 2 && dist < 0.01 * pm.model->diagonal) {
        seen = true;
        break;
      }
    }
    if (!seen) distinct.push_back(std::move(h));
  }
  hyps = std::move(distinct);
  // Every pose by the scan points it explains (cheap), the best by both coverages, and the
  // best of those refined by ICP and verified on the fine subsample.
  for (Hypothesis& h : hyps) verify(c, pm, c.coarse, h, /*scan_side_only=*/true);
  std::stable_sort(hyps.begin(), hyps.end(), [](const Hypothesis& a, const Hypothesis& b) {
    return a.coverage > b.coverage;
  });
  const std::size_t coarse = std::min<std::size_t>(hyps.size(), 10);
  for (std::size_t k = 0; k < coarse; ++k) verify(c, pm, c.coarse, hyps[k]);
  std::stable_sort(hyps.begin(), hyps.begin() + coarse,
                   [](const Hypothesis& a, const Hypothesis& b) { return a.score > b.score; });
  std::vector<Hypothesis> refined;
  for (std::size_t k = 0; k < coarse && refined.size() < 4; ++k) {
    if (hyps[k].score <= 0) break;
    bool duplicate = false;
    for (const Hypothesis& r : refined) {
      const auto [deg, dist] = pose_difference(pm, r.pose, hyps[k].pose);
      duplicate = duplicate || (deg < 5 && dist < 0.01 * pm.model->diagonal);
    }
    if (duplicate) continue;
    Hypothesis h = hyps[k];
    refine(c, pm, h);
    verify(c, pm, c.subsample, h);
    refined.push_back(h);
  }
  if (refined.empty()) return result;
  std::stable_sort(refined.begin(), refined.end(),
                   [](const Hypothesis& a, const Hypothesis& b) { return a.score > b.score; });
  const Hypothesis& best = refined.front();
  m.score = best.score;
  m.rank = best.score - 0.1 * best.rms / pm.inlier;
  m.surfaces = static_cast<int>(pm.model->features.size());
  m.coverage = best.coverage;
  m.model_coverage = best.model_coverage;
  m.rms = best.rms;
  m.pose = best.pose;
  for (const auto& [s, f] : best.pairs)
    m.faces.push_back({c.q.features[s].faces, pm.model->features[f].faces});
  std::vector<std::string> why;
  if (pm.model->axisymmetric)
    why.push_back("an axisymmetric part: rotation about its axis is free");
  if (pm.model->spherical) why.push_back("a sphere: rotation about its centre is free");
  for (std::size_t k = 1; k < refined.size(); ++k) {
    const auto [deg, dist] = pose_difference(pm, best.pose, refined[k].pose);
    if (refined[k].score >= best.score - 0.02 && (deg > 5 || dist > 0.01 * pm.model->diagonal))
      m.alternatives.push_back(refined[k].pose);
  }
  if (!m.alternatives.empty())
    why.push_back("other poses explain the view as well (a symmetric part or view)");
  if (best.free_directions > 0 && !pm.model->axisymmetric && !pm.model->spherical)
    why.push_back("the surfaces seen leave " + std::to_string(best.free_directions) +
                  " translation direction(s) free");
  for (const std::string& w : why) m.ambiguity += (m.ambiguity.empty() ? "" : "; ") + w;
  m.ambiguous = !why.empty();
  result.distances = std::move(refined.front().distances);
  return result;
}

// Area the points cover on the plane: occupied cells of three point spacings (holes and
// notches stay empty, unlike a convex hull).
double covered_area(const Plane& plane, const std::vector<V>& points, double spacing) {
  if (points.size() < 3 || spacing <= 0) return 0;
  V u, v;
  orthonormal_frame(plane.normal, u, v);
  const double cell = 3 * spacing;
  std::vector<std::pair<long long, long long>> cells;
  for (const V& x : points)
    cells.emplace_back(static_cast<long long>(std::floor(u.dot(x) / cell)),
                       static_cast<long long>(std::floor(v.dot(x) / cell)));
  std::sort(cells.begin(), cells.end());
  return static_cast<double>(std::unique(cells.begin(), cells.end()) - cells.begin()) * cell * cell;
}

}  // namespace

Query make_query(std::span<const V> positions, std::span<const V> normals,
                 std::span<const int> labels, std::span<const std::optional<Surface>> faces,
                 double spacing, double noise, std::optional<V> sensor, int min_points) {
  Query q;
  q.points.assign(positions.begin(), positions.end());
  q.normals.assign(normals.begin(), normals.end());
  q.sensor = sensor;
  q.spacing = spacing;
  q.noise = noise;
  std::vector<int> count(faces.size(), 0);
  std::vector<V> normal_sum(faces.size(), V::Zero()), centroid(faces.size(), V::Zero());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const int f = labels[i];
    if (f < 0 || f >= static_cast<int>(faces.size())) continue;
    ++count[f];
    centroid[f] += positions[i];
    if (!normals.empty()) normal_sum[f] += normals[i];
  }
  std::vector<std::vector<V>> members(faces.size());
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] >= 0 && labels[i] < static_cast<int>(faces.size()) && faces[labels[i]] &&
        std::holds_alternative<Plane>(*faces[labels[i]]))
      members[labels[i]].push_back(positions[i]);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (!faces[f] || count[f] < min_points) continue;
    Surface s = *faces[f];
    if (auto* p = std::get_if<Plane>(&s)) {
      const V towards = !normals.empty() ? normal_sum[f]
                        : sensor         ? V(*sensor - centroid[f] / count[f])
                                         : p->normal;
      if (p->normal.dot(towards) < 0) p->normal = -p->normal;
    }
    const double area = std::holds_alternative<Plane>(s)
                            ? covered_area(std::get<Plane>(s), members[f], spacing)
                            : 0.0;
    q.features.push_back({s, static_cast<double>(count[f]), {static_cast<int>(f)}, area});
  }
  std::stable_sort(q.features.begin(), q.features.end(),
                   [](const Feature& a, const Feature& b) { return a.weight > b.weight; });
  return q;
}

SearchResult search(const ModelIndex& index, const Query& q, const SearchOptions& opt) {
  SearchResult result;
  result.models = static_cast<int>(index.models.size());
  if (q.points.empty() || q.features.empty()) return result;
  Context c{q, opt, {}, 0, {}, {}, V::Zero(), {}, nullptr, 0};
  for (int i = 0; i < static_cast<int>(q.features.size()) &&
                  static_cast<int>(c.scan_features.size()) < opt.scan_features;
       ++i)
    if (q.features[i].weight >= 0.02 * q.features[0].weight) c.scan_features.push_back(i);
  for (int s : c.scan_features) c.scan_weight += q.features[s].weight;
  const std::size_t n = q.points.size();
  for (std::size_t k = 0, m = std::min(n, opt.verify_points); k < m; ++k)
    c.subsample.push_back(static_cast<int>(k * n / m));
  for (std::size_t k = 0, m = std::min(n, opt.verify_points / 3); k < m; ++k)
    c.coarse.push_back(static_cast<int>(k * n / m));
  for (const V& p : q.points) c.scan_centroid += p;
  c.scan_centroid /= static_cast<double>(n);
  if (q.sensor) {
    std::vector<V>& rays = c.ray_dirs;
    for (int i : c.subsample) rays.push_back((q.points[i] - *q.sensor).normalized());
    c.rays = std::make_unique<KnnIndex>(rays);
    std::vector<double> gaps;
    std::vector<Neighbor> nn;
    for (std::size_t i = 0; i < rays.size(); i += 7) {
      c.rays->nearest(rays[i], 2, nn);
      if (nn.size() == 2) gaps.push_back(std::sqrt(nn[1].squared_distance));
    }
    std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
    c.ray_spacing = gaps.empty() ? 0 : gaps[gaps.size() / 2];
  }
  // The scan's extent: a lower bound of its diameter (farthest-point sweeps), which no model
  // smaller than the scan can reach.
  double extent = 0;
  V from = q.points[c.subsample[0]];
  for (int sweep = 0; sweep < 3; ++sweep) {
    V far = from;
    for (int i : c.subsample)
      if ((q.points[i] - from).squaredNorm() > (far - from).squaredNorm()) far = q.points[i];
    extent = std::max(extent, (far - from).norm());
    from = far;
  }
  c.cap = 3 * q.noise + 0.003 * extent;

  std::vector<std::pair<double, std::size_t>> ranked;
  for (std::size_t i = 0; i < index.models.size(); ++i) {
    const IndexedModel& m = index.models[i];
    if (!m.error.empty() || m.features.empty()) continue;
    Prepared pm;
    set_tolerances(pm, m, q, opt);
    const double s = prefilter(c, pm, extent);
    if (s > 0) ranked.push_back({s, i});
  }
  // Equal signatures (a family of blocks that differ in a hole or a bump) go by how tightly the
  // model's size fits the scan's extent: the smallest model the view fits in first, so that a
  // cut through a tie keeps the part's own size rather than whichever was indexed first.
  const auto tightness = [&](std::size_t i) { return extent / index.models[i].diagonal; };
  std::stable_sort(ranked.begin(), ranked.end(), [&](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first > b.first;
    return tightness(a.second) > tightness(b.second);
  });
  if (static_cast<int>(ranked.size()) > opt.candidates) ranked.resize(opt.candidates);
  result.candidates = static_cast<int>(ranked.size());
  std::vector<Candidate> found;
  for (const auto& [s, i] : ranked) {
    Prepared pm;
    prepare(pm, index.models[i], q, opt);
    Candidate m = best_match(c, pm);
    if (m.match.score > 0) found.push_back(std::move(m));
  }
  std::stable_sort(found.begin(), found.end(), [](const Candidate& a, const Candidate& b) {
    return a.match.rank > b.match.rank;
  });
  // Models that explain the view about equally well: the simplest goes first, as the
  // lowest-order explanation, unless one with more surfaces explains points it cannot (a
  // cylinder 0.5 mm proud of a face): a sign test over the verifying points whose distances to
  // the two models differ by more than two noise sigmas. A difference the view does not reach
  // (a blind hole's unseen bottom) leaves the simplest first, and the answer ambiguous.
  std::size_t tied = std::min<std::size_t>(1, found.size());
  while (tied < found.size() && found[0].match.rank - found[tied].match.rank < 0.005) ++tied;
  std::stable_sort(found.begin(), found.begin() + tied, [](const Candidate& a, const Candidate& b) {
    return a.match.surfaces < b.match.surfaces;
  });
  const auto evidence = [margin = 2 * q.noise](const Candidate& a,
                                               const Candidate& b) {  // for b over a
    int b_better = 0, a_better = 0;
    for (std::size_t k = 0; k < a.distances.size() && k < b.distances.size(); ++k) {
      b_better += a.distances[k] > b.distances[k] + margin;
      a_better += b.distances[k] > a.distances[k] + margin;
    }
    return (b_better - a_better) /
           std::sqrt(std::max(1.0, static_cast<double>(b_better + a_better)));
  };
  std::size_t chosen = 0;
  for (std::size_t k = 1; k < tied; ++k)
    if (found[k].match.surfaces > found[chosen].match.surfaces &&
        evidence(found[chosen], found[k]) > 3)
      chosen = k;
  if (!found.empty())
    std::rotate(found.begin(), found.begin() + chosen, found.begin() + chosen + 1);
  for (std::size_t k = 1; k < tied; ++k)
    if (std::abs(evidence(found[0], found[k])) <= 3) {
      Match& best = found[0].match;
      best.ambiguity += (best.ambiguity.empty() ? "" : "; ") +
                        std::string("another model explains the view as well: ") +
                        found[k].match.path;
      best.ambiguous = true;
      break;
    }
  for (Candidate& f : found) result.results.push_back(std::move(f.match));
  if (static_cast<int>(result.results.size()) > opt.k) result.results.resize(opt.k);
  return result;
}

}  // namespace c2c::retrieve
