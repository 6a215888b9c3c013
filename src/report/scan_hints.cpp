#include "c2c/report/scan_hints.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

namespace c2c::report {

namespace {

using Key = std::array<long long, 3>;

struct Cell {
  std::size_t total = 0;
  std::vector<int> flagged;
};

// Flagged points grouped into clusters: cells (of size `cell`) where at least `fraction` of the
// candidate points (and 5 or more) are flagged, joined across their 26 neighbours, with the
// flagged points of the cells around them.
std::vector<std::vector<int>> clusters(std::span<const Eigen::Vector3d> positions,
                                       const Eigen::Vector3d& lo, double cell, double fraction,
                                       const std::function<int(std::size_t)>& state) {
  std::map<Key, Cell> cells;  // ordered: the same input gives the same clusters
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const int s = state(i);  // -1: not a candidate, 0: candidate, 1: flagged
    if (s < 0) continue;
    const Eigen::Vector3d q = (positions[i] - lo) / cell;
    Cell& c =
        cells[{static_cast<long long>(std::floor(q.x())), static_cast<long long>(std::floor(q.y())),
               static_cast<long long>(std::floor(q.z()))}];
    ++c.total;
    if (s > 0) c.flagged.push_back(static_cast<int>(i));
  }
  auto hot = [&](const Cell& c) {
    return c.flagged.size() >= 5 && c.flagged.size() >= fraction * c.total;
  };
  std::map<Key, bool> seen;
  std::vector<std::vector<int>> out;
  for (const auto& [key, c] : cells) {
    if (!hot(c) || seen[key]) continue;
    std::vector<int> members;
    std::vector<Key> stack{key};
    seen[key] = true;
    while (!stack.empty()) {
      const Key k = stack.back();
      stack.pop_back();
      const Cell& here = cells.at(k);
      members.insert(members.end(), here.flagged.begin(), here.flagged.end());
      for (long long dx = -1; dx <= 1; ++dx)
        for (long long dy = -1; dy <= 1; ++dy)
          for (long long dz = -1; dz <= 1; ++dz) {
            const Key nk{k[0] + dx, k[1] + dy, k[2] + dz};
            const auto it = cells.find(nk);
            if (it == cells.end() || seen[nk]) continue;
            seen[nk] = true;
            if (hot(it->second)) {
              stack.push_back(nk);
            } else {  // the cluster's rim: its flagged points belong to it, the cell grows nothing
              const auto& rim = it->second.flagged;
              members.insert(members.end(), rim.begin(), rim.end());
            }
          }
    }
    std::sort(members.begin(), members.end());
    out.push_back(std::move(members));
  }
  return out;
}

void place(ScanHint& h, std::span<const Eigen::Vector3d> positions, const std::vector<int>& ids) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i : ids) c += positions[i];
  c /= static_cast<double>(ids.size());
  // Radius: the 90th percentile distance (a stray noisy point at the rim does not widen it).
  std::vector<double> d;
  for (int i : ids) d.push_back((positions[i] - c).norm());
  const auto at = d.begin() + static_cast<std::ptrdiff_t>(0.9 * (d.size() - 1));
  std::nth_element(d.begin(), at, d.end());
  h.center = c;
  h.radius = *at;
  h.points = ids.size();
}

std::string face_name(const ConversionReport& rep, int f) {
  const auto& face = rep.faces[f];
  return "face " + std::to_string(f) + " (" +
         (face.surface ? kind_name(kind_of(*face.surface)) : "unknown") + ")";
}

std::string number(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x;
  return s.str();
}

// Largest first, at most `keep`.
void keep_largest(std::vector<ScanHint>& hints, std::size_t keep) {
  std::stable_sort(hints.begin(), hints.end(),
                   [](const ScanHint& a, const ScanHint& b) { return a.points > b.points; });
  if (hints.size() > keep) hints.resize(keep);
}

}  // namespace

std::vector<ScanHint> scan_hints(std::span<const Eigen::Vector3d> positions,
                                 std::span<const int> labels, std::span<const double> residuals,
                                 const ConversionReport& rep, const ShapeMesh& mesh,
                                 std::span<const int> model_faces, const ScanHintOptions& opt) {
  const int nfaces = static_cast<int>(rep.faces.size());
  const std::string& unit = rep.files.unit;
  auto valid_face = [&](int f) { return f >= 0 && f < nfaces; };

  // Where each face lies in the model: area-weighted centroid and extent of its triangles.
  std::vector<Eigen::Vector3d> centre(nfaces, Eigen::Vector3d::Zero());
  std::vector<double> weight(nfaces, 0), extent(nfaces, 0);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const int mf = mesh.triangle_face[t];
    const int f = mf >= 0 && mf < static_cast<int>(model_faces.size()) ? model_faces[mf] : -1;
    if (!valid_face(f)) continue;
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]],
                          &c = mesh.vertices[tri[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    centre[f] += area * (a + b + c) / 3;
    weight[f] += area;
  }
  for (int f = 0; f < nfaces; ++f)
    if (weight[f] > 0) centre[f] /= weight[f];
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const int mf = mesh.triangle_face[t];
    const int f = mf >= 0 && mf < static_cast<int>(model_faces.size()) ? model_faces[mf] : -1;
    if (!valid_face(f)) continue;
    for (int v : mesh.triangles[t])
      extent[f] = std::max(extent[f], (mesh.vertices[v] - centre[f]).norm());
  }

  std::vector<ScanHint> out;
  // Faces no point saw.
  for (int f = 0; f < nfaces; ++f)
    if (rep.faces[f].inferred && weight[f] > 0)
      out.push_back({"inferred", f, centre[f], extent[f], 0,
                     face_name(rep, f) + " was inferred: no point saw it"});

  if (!positions.empty()) {
    Eigen::Vector3d lo = positions[0], hi = positions[0];
    for (const auto& p : positions) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const double cell = opt.cell > 0 ? opt.cell : std::max(0.025 * (hi - lo).norm(), 1e-12);
    const std::size_t min_points = std::max(opt.min_points, positions.size() / 2000);

    std::vector<ScanHint> unexplained;
    for (const auto& ids :
         clusters(positions, lo, cell, 0.5, [&](std::size_t i) { return labels[i] < 0 ? 1 : 0; })) {
      if (ids.size() < min_points) continue;
      ScanHint h{"unexplained", -1, {}, 0, 0, ""};
      place(h, positions, ids);
      h.note = std::to_string(ids.size()) + " points no surface explains";
      unexplained.push_back(h);
    }
    keep_largest(unexplained, opt.max_per_kind);
    out.insert(out.end(), unexplained.begin(), unexplained.end());

    std::vector<ScanHint> poor;
    auto limit = [&](int f) { return opt.residual_sigmas * std::max(rep.noise, rep.faces[f].rms); };
    for (const auto& ids : clusters(positions, lo, cell, opt.flagged_fraction, [&](std::size_t i) {
           const int f = labels[i];
           if (!valid_face(f)) return -1;
           return std::abs(residuals[i]) > limit(f) ? 1 : 0;
         })) {
      if (ids.size() < min_points) continue;
      std::map<int, std::size_t> votes;
      double worst = 0;
      for (int i : ids) {
        ++votes[labels[i]];
        worst = std::max(worst, std::abs(residuals[i]));
      }
      const int face =
          std::max_element(votes.begin(), votes.end(), [](const auto& a, const auto& b) {
            return a.second < b.second;
          })->first;
      ScanHint h{"high_residual", face, {}, 0, 0, ""};
      place(h, positions, ids);
      h.note = std::to_string(ids.size()) + " points far from " + face_name(rep, face) +
               ", up to " + number(worst) + " " + unit;
      poor.push_back(h);
    }
    keep_largest(poor, opt.max_per_kind);
    out.insert(out.end(), poor.begin(), poor.end());
  }

  // Faces with far fewer points per area than the typical face (area-weighted median).
  std::vector<std::pair<double, double>> density;  // (points per area, area)
  double total_area = 0;
  for (const ReportFace& f : rep.faces)
    if (!f.inferred && f.area > 0 && f.points > 0) {
      density.push_back({f.points / f.area, f.area});
      total_area += f.area;
    }
  if (density.size() >= 2) {
    std::sort(density.begin(), density.end());
    double acc = 0, median = density.back().first;
    for (const auto& [d, a] : density)
      if ((acc += a) >= 0.5 * total_area) {
        median = d;
        break;
      }
    std::vector<ScanHint> sparse;
    for (int f = 0; f < nfaces; ++f) {
      const ReportFace& face = rep.faces[f];
      if (face.inferred || face.area <= 0 || face.points == 0 || weight[f] <= 0) continue;
      const double ratio = face.points / face.area / median;
      if (ratio >= opt.low_density_ratio) continue;
      sparse.push_back(
          {"low_density", f, centre[f], extent[f], face.points,
           face_name(rep, f) + " has " + number(100 * ratio) + "% of the typical point density"});
    }
    keep_largest(sparse, opt.max_per_kind);
    out.insert(out.end(), sparse.begin(), sparse.end());
  }
  return out;
}

}  // namespace c2c::report
