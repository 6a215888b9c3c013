// Points sampled on exact analytic surfaces, full or partial, with noise along the normal, in
// random poses: the controlled data behind the fitting tests and the noise characterisation
// benchmark (the seed's recommendation 3). Sampling of whole CAD models comes with the synth issue.
#pragma once

#include <random>
#include <vector>

#include "c2c/fit/surface.h"

namespace c2c::synth {

struct Sample {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;  // exact normals at the noise-free points
  double size = 1;  // characteristic size of the surface (noise is relative to it)
};

Eigen::Matrix3d random_rotation(std::mt19937_64& rng);

// A surface of `kind` with size about `scale` in a random pose (radii ratios and cone half-angles
// vary with the rng: cones 10 to 60 degrees, tori with major / minor radius 2 to 4, B-splines
// square sheets of side 2 scale with swells of 1 to 2.5 waves, a quarter of the side high).
Surface random_surface(SurfaceKind kind, double scale, std::mt19937_64& rng);

// `coverage` in (0, 1]: the angular fraction around the axis (cylinder, cone, torus), the area
// fraction of a sphere cap, the side fraction of a plane square or a B-spline's u range. Gaussian
// noise `sigma` (absolute) along the normal. Area-uniform (a B-spline: uniform in its parameters).
Sample sample_surface(const Surface& s, double coverage, int n, double sigma, std::mt19937_64& rng,
                      double scale = 1);

// The characteristic size sample_surface reports for s at full coverage.
double surface_size(const Surface& s, double scale = 1);

}  // namespace c2c::synth
