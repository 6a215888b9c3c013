#include "c2c/neigh/scan_stats.h"

#include <tbb/parallel_for.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "c2c/core/error.h"
#include "c2c/neigh/knn_index.h"

namespace c2c {

namespace {

constexpr int kQuadParams = 6;  // h = a u^2 + b uv + c v^2 + d u + e v + f

// Unbiased residual variance of a quadratic height fit to the neighbourhood, in its PCA frame;
// negative when the neighbourhood is degenerate.
double local_variance(const std::vector<Eigen::Vector3d>& points, const std::vector<Neighbor>& nb) {
  const int m = static_cast<int>(nb.size());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Neighbor& x : nb) mean += points[x.id];
  mean /= m;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Neighbor& x : nb) {
    const Eigen::Vector3d d = points[x.id] - mean;
    cov.noalias() += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  const Eigen::Matrix3d frame = es.eigenvectors();  // columns: normal, then the two tangents
  if (es.eigenvalues()[1] <= 0) return -1;
  const double scale = std::sqrt(es.eigenvalues()[2] / m);  // conditions the quadratic terms
  Eigen::MatrixXd a(m, kQuadParams);
  Eigen::VectorXd h(m);
  for (int r = 0; r < m; ++r) {
    const Eigen::Vector3d d = frame.transpose() * (points[nb[r].id] - mean);
    const double u = d[1] / scale, v = d[2] / scale;
    a.row(r) << u * u, u * v, v * v, u, v, 1.0;
    h[r] = d[0];
  }
  const Eigen::VectorXd coef = a.colPivHouseholderQr().solve(h);
  return (a * coef - h).squaredNorm() / (m - kQuadParams);
}

}  // namespace

ScanStats compute_scan_stats(const std::vector<Eigen::Vector3d>& points, const KnnIndex& index,
                             const ScanStatsOptions& options) {
  const std::size_t n = points.size();
  constexpr std::size_t kMinPoints = kQuadParams + 2;
  if (n < kMinPoints)
    throw Error(ErrorCode::kInput, "scan statistics need at least " + std::to_string(kMinPoints) +
                                       " points, the scan has " + std::to_string(n));
  ScanStats stats;
  stats.points = n;
  stats.bbox = bounding_box(points);
  if (stats.bbox.diagonal() == 0)
    throw Error(ErrorCode::kInput, "all " + std::to_string(n) +
                                       " points are identical: there is no surface to measure");
  auto median_of = [](std::vector<double>& v) {
    std::erase_if(v, [](double x) { return !(x >= 0); });
    if (v.empty()) return 0.0;
    auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
  };
  // Noise at neighbourhood size k, with the neighbourhoods' median radius. When the noise is
  // not small against that radius, the local fit explains the noise itself and reads low, so k
  // grows (fourfold, on fewer samples) until the neighbourhoods are wide compared with the noise.
  int k = static_cast<int>(std::min<std::size_t>(options.k, n - 1));
  std::size_t samples = std::min(n, options.max_samples);
  for (;;) {
    std::vector<double> nearest(samples, 0), variance(samples, -1), radius(samples, 0);
    tbb::parallel_for(std::size_t{0}, samples, [&](std::size_t s) {
      const std::size_t i = s * n / samples;
      std::vector<Neighbor> nb;
      index.nearest(points[i], k + 1, nb);
      // Spacing: the nearest point at a non-zero distance (duplicates are not spacing).
      nearest[s] = -1;
      for (const Neighbor& x : nb)
        if (x.squared_distance > 0) {
          nearest[s] = std::sqrt(x.squared_distance);
          break;
        }
      radius[s] = std::sqrt(nb.back().squared_distance);
      variance[s] = local_variance(points, nb);
    });
    if (stats.spacing == 0) stats.spacing = median_of(nearest);
    // The median of a chi-square variable with nu degrees of freedom is about
    // nu (1 - 2 / (9 nu))^3 (Wilson-Hilferty), so the median variance underestimates sigma^2.
    const double nu = static_cast<double>(k + 1 - kQuadParams);
    const double median_factor = std::pow(1.0 - 2.0 / (9.0 * nu), 3);
    stats.noise = std::sqrt(median_of(variance) / median_factor);
    const double r = median_of(radius);
    if (stats.noise < 0.3 * r ||
        4 * static_cast<std::size_t>(k) > std::min<std::size_t>(n / 4, 2000))
      break;
    k *= 4;
    samples = std::max<std::size_t>(500, samples / 4);
  }
  return stats;
}

}  // namespace c2c
