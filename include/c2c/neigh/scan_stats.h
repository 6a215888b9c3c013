// ScanStats: the scan's bounding box, sampling spacing and noise, from which every later tolerance
// defaults, so that users never have to know the scan's units.
#pragma once

#include "c2c/core/point_cloud.h"

namespace c2c {

class KnnIndex;

struct ScanStats {
  BoundingBox bbox;
  double spacing = 0;  // median distance from a point to its nearest other point
  // Robust estimate of the standard deviation of the points about the surface: per point, the
  // rms residual of a local quadratic height fit over its neighbours (which removes the bias of
  // curvature), corrected for the fit's degrees of freedom; the median over points, corrected
  // for the median of the chi-square law.
  double noise = 0;
  std::size_t points = 0;
};

struct ScanStatsOptions {
  int k = 24;                       // neighbours of each local fit
  std::size_t max_samples = 20000;  // points sampled for the estimates (evenly by index)
};

// Throws c2c::Error(kInput) when there are too few points or they are all identical.
ScanStats compute_scan_stats(const std::vector<Eigen::Vector3d>& points, const KnnIndex& index,
                             const ScanStatsOptions& options = {});

}  // namespace c2c
