// Where more scanning would help (the seed's per-point error, made into places a person can act
// on): clusters of points their face explains poorly, clusters no surface explains, faces whose
// point density is far below the rest, and faces no point saw.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "c2c/brep/tessellation.h"
#include "c2c/report/conversion_report.h"

namespace c2c::report {

struct ScanHintOptions {
  double cell = 0;  // clustering cell size; 0: 2.5% of the bounding-box diagonal
  // A point is poorly explained beyond this many noise sigmas (or face rms)
  double residual_sigmas = 3;
  double flagged_fraction = 0.3;   // ... and a cell is flagged when this share of its points are
  std::size_t min_points = 20;     // smallest cluster reported (also at least 0.05% of the points)
  double low_density_ratio = 0.3;  // face density below this fraction of the median is low
  std::size_t max_per_kind = 10;   // largest clusters kept per kind
};

// labels/residuals: one per position (label -1: unassigned). mesh + model_faces (report face id
// of each mesh face) locate the inferred and low-density faces; an empty mesh skips those.
std::vector<ScanHint> scan_hints(std::span<const Eigen::Vector3d> positions,
                                 std::span<const int> labels, std::span<const double> residuals,
                                 const ConversionReport& report, const ShapeMesh& mesh,
                                 std::span<const int> model_faces,
                                 const ScanHintOptions& options = {});

}  // namespace c2c::report
