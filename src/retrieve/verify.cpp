#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "matching.h"

namespace c2c::retrieve::detail {

namespace {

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

}  // namespace

void set_tolerances(Prepared& p, const IndexedModel& m, const Query& q, const SearchOptions& opt) {
  p.model = &m;
  p.size_tol = 3 * q.noise + 0.002 * m.diagonal;
  p.distance_tol = 3 * q.noise + 0.01 * m.diagonal;
  p.inlier = 3 * q.noise + 0.003 * m.diagonal;
  p.sample_spacing = std::sqrt(m.area / std::max<std::size_t>(1, m.samples.size()));
  p.features = std::min<int>(opt.model_features, static_cast<int>(m.features.size()));
}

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

}  // namespace c2c::retrieve::detail
