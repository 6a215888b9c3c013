// Parameter errors of a fitted surface against the truth, independent of how either is written
// down: position error as a fraction of a size, radius relative error, axis angle.
#pragma once

#include "c2c/fit/surface.h"

namespace c2c::eval {

struct ParamError {
  bool same_kind = false;
  // |position error| / size (plane offset, centre, apex, axis line distance; a B-spline's largest
  // distance from the truth over a grid of it)
  double position = 0;
  double radius = 0;  // max relative error of the radii (for cones: half-angle error, radians)
  double angle = 0;   // axis / normal angle, radians
};

// Angle between directions; `oriented` false treats a and -a as the same axis.
double axis_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, bool oriented);

ParamError compare_surfaces(const Surface& fit, const Surface& truth, double size);

}  // namespace c2c::eval
