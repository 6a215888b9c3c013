// The one palette cloud2cad shows faces in: the STEP file's face colours, the segments PLY and the
// HTML report (which gets it with its data) all take their colours from here. Faces by surface
// kind (as report.json names kinds), faces by id (golden-angle hues, so that neighbours differ),
// and points on no face.
#pragma once
#include <array>
#include <string_view>

#include "c2c/core/point_cloud.h"

namespace c2c {

using Colour = std::array<double, 3>;  // red, green, blue in [0, 1]

// "plane", "cylinder", "sphere", "cone", "torus", "bspline"; any other name (an unknown
// region's "unknown") has the unknown kind's colour.
Colour kind_colour(std::string_view kind);
Colour face_colour(int face);  // a face id; below 0 (no face): unassigned_colour()
Colour unassigned_colour();

Rgb to_rgb(const Colour& c);  // bytes, rounded

}  // namespace c2c
