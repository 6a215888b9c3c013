// A virtual range scanner: from each viewpoint, a regular grid of rays (perspective, aimed at the
// model's centre, the field of view just covering its bounding sphere) is cast against the exact
// model; the first hit of each ray is a return, with Gaussian range noise along the ray, and
// returns at grazing incidence are dropped, as real triangulation and time-of-flight scanners
// lose them. One view keeps its organised grid; several views are merged into one cloud.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "c2c/synth/sample_model.h"

namespace c2c::synth {

struct ScanView {
  Eigen::Vector3d where;     // a direction from the model's centre, or a position
  bool is_position = false;  // false: the scanner stands at 2.5 diagonals along the direction
};

struct ScannerOptions {
  int width = 256;  // rays per view, horizontally and vertically
  int height = 256;
  double range_noise = 0;         // sigma along the ray, as a fraction of the bbox diagonal
  double max_incidence_deg = 80;  // returns hitting more obliquely than this are dropped
  std::uint64_t seed = 1;
};

// n views spread evenly in azimuth, 35 degrees above the horizontal (z up), starting at azimuth
// 30 degrees: the usual turntable set-up. n = 1 gives a single oblique view.
std::vector<ScanView> turntable_views(int n);

// Ground truth as for sample_model; every point carries its exact outward normal. Throws
// c2c::Error(kInput) when no ray hits the model.
ModelScan scan_model(const Shape& model, const std::vector<ScanView>& views,
                     const ScannerOptions& options = {});

}  // namespace c2c::synth
