#include "c2c/retrieve/search.h"

#include <algorithm>
#include <cmath>

#include "c2c/neigh/knn_index.h"
#include "matching.h"

namespace c2c::retrieve {

namespace {

using detail::Candidate;
using detail::Context;
using detail::Prepared;
using detail::V;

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
    // Free-form faces are no features: no model's index holds one to match them.
    if (!faces[f] || kind_of(*faces[f]) == SurfaceKind::kBSpline || count[f] < min_points) continue;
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
    detail::set_tolerances(pm, m, q, opt);
    const double s = detail::prefilter(c, pm, extent);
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
    detail::prepare(pm, index.models[i], q, opt);
    Candidate m = detail::best_match(c, pm);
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

namespace {

nlohmann::json pose_json(const Eigen::Isometry3d& T) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
  return rows;
}

}  // namespace

nlohmann::json search_json(const SearchResult& result) {
  nlohmann::json results = nlohmann::json::array();
  for (const Match& m : result.results) {
    nlohmann::json faces = nlohmann::json::array();
    for (const auto& f : m.faces)
      faces.push_back({{"scan_faces", f.scan_faces}, {"model_faces", f.model_faces}});
    nlohmann::json alternatives = nlohmann::json::array();
    for (const auto& p : m.alternatives) alternatives.push_back(pose_json(p));
    results.push_back({{"path", m.path},
                       {"score", m.score},
                       {"coverage", m.coverage},
                       {"model_coverage", m.model_coverage},
                       {"rms", m.rms},
                       {"pose", pose_json(m.pose)},
                       {"faces", faces},
                       {"ambiguous", m.ambiguous},
                       {"ambiguity", m.ambiguity},
                       {"alternatives", alternatives}});
  }
  return {{"results", results}, {"models", result.models}, {"candidates", result.candidates}};
}

}  // namespace c2c::retrieve
