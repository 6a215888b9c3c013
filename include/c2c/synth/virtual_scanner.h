// A virtual range scanner: from each viewpoint, a regular grid of rays (perspective, aimed at the
// model's centre, the field of view just covering its bounding sphere) is cast against the exact
// model (and a table under it, when asked); the first hit of each ray is a return, which the
// sensor model then corrupts, and returns at grazing incidence are dropped, as real triangulation
// and time-of-flight scanners lose them. One view keeps its organised grid; several views are
// merged into one cloud.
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

// How the scanner errs.
//   kIdeal: Gaussian noise along the ray of the same sigma everywhere, nothing else.
//   kDepthCamera: a structured-light depth camera like the Kinect v1 (Khoshelham and Elberink
//     2012), scaled to the part: the error lives in disparity, which is inversely proportional to
//     depth, so the depth noise grows with depth squared (range_noise is its sigma at the depth
//     of the model's centre), most of it shared by neighbouring pixels (the camera matches
//     blocks of 7 x 7 pixels to find a disparity); disparities are quantised in steps of twice that
//     sigma there (the Kinect's 1/8 pixel: about 2.9 mm at 1 m against 1.5 mm of noise), which lays
//     the points in terraces; a smooth warp of the disparity over the image (calibration error) of
//     `warp` noise sigmas rms; mixed pixels at depth discontinuities (a return between the
//     foreground and the background, on no face: its ground truth is -1); and drop-outs that grow
//     from 20 degrees below max_incidence_deg to it.
enum class SensorModel { kIdeal, kDepthCamera };

struct ScannerOptions {
  int width = 256;  // rays per view, horizontally and vertically
  int height = 256;
  // Sigma along the ray (kDepthCamera: of depth, at the depth of the model's centre), as a
  // fraction of the bbox diagonal.
  double range_noise = 0;
  double max_incidence_deg = 80;  // returns hitting more obliquely than this are dropped
  SensorModel sensor = SensorModel::kIdeal;
  double warp = 1.5;          // kDepthCamera: rms of the smooth warp, in noise sigmas
  double mixed_pixels = 0.5;  // kDepthCamera: share of the pixels at a depth jump that mix
  double correlated = 0.7;    // kDepthCamera: share of the noise variance neighbours share
  // A table under the model: the plane of the bounding box's lowest z, two diagonals square,
  // one more ground-truth face (GroundTruth::support), seen wherever the model does not hide it.
  bool table = false;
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
