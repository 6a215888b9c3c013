// Internal to synth: the virtual scanner's returns of one view as an image, and the sensor
// models that corrupt them (virtual_scanner.h describes both).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <random>
#include <vector>

#include "c2c/synth/virtual_scanner.h"

namespace c2c::synth::detail {

struct Return {
  Eigen::Vector3d point;   // exact, on the face (or the table)
  Eigen::Vector3d normal;  // exact, facing the scanner
  int face = -1;           // -1 once the return is a mixed pixel on no face
  double cos_incidence = 1;
};

struct ViewImage {
  int width = 0, height = 0;
  Eigen::Vector3d eye, forward;               // where the scanner stands, its optical axis (unit)
  double half_fov = 0;                        // tan of half the field of view
  double centre_depth = 0;                    // depth of the model's centre along the optical axis
  std::vector<std::optional<Return>> pixels;  // row-major; nullopt where no ray hit
  // The unit ray through pixel (row, col).
  Eigen::Vector3d ray(int row, int col) const;
};

// Gaussian noise of `sigma` along each ray, drawn from `unit` (one distribution for every view of
// a scan: it keeps a spare draw between calls) in pixel order.
void apply_ideal(ViewImage& image, double sigma, std::mt19937_64& rng,
                 std::normal_distribution<double>& unit);

// The depth camera of ScannerOptions::kDepthCamera; `sigma` is the depth noise at the model's
// centre (0: no noise, no terraces, no warp). Pixels may be dropped (nullopt) or become mixed.
void apply_depth_camera(ViewImage& image, double sigma, const ScannerOptions& options,
                        std::mt19937_64& rng);

}  // namespace c2c::synth::detail
