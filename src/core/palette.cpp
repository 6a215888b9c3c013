#include "c2c/core/palette.h"

#include <algorithm>
#include <cmath>

namespace c2c {

Colour kind_colour(std::string_view kind) {
  if (kind == "plane") return {0.36, 0.55, 0.85};
  if (kind == "cylinder") return {0.88, 0.65, 0.24};
  if (kind == "sphere") return {0.35, 0.70, 0.42};
  if (kind == "cone") return {0.78, 0.37, 0.72};
  if (kind == "torus") return {0.85, 0.38, 0.30};
  if (kind == "bspline") return {0.55, 0.48, 0.36};
  return {0.60, 0.60, 0.60};
}

Colour unassigned_colour() { return {0.62, 0.62, 0.62}; }

Colour face_colour(int face) {
  if (face < 0) return unassigned_colour();
  // Hue steps of the golden ratio of a turn, at value 230/255 and saturation 0.75.
  const double h = std::fmod(face * 0.618033988749895, 1.0) * 6;
  const int i = static_cast<int>(h);
  const double f = h - i;
  const double v = 230.0 / 255, s = 0.75, p = v * (1 - s), q = v * (1 - s * f),
               t = v * (1 - s * (1 - f));
  switch (i % 6) {
    case 0:
      return {v, t, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, t};
    case 3:
      return {p, q, v};
    case 4:
      return {t, p, v};
    default:
      return {v, p, q};
  }
}

Rgb to_rgb(const Colour& c) {
  Rgb out;
  for (int k = 0; k < 3; ++k)
    out[k] = static_cast<std::uint8_t>(std::lround(std::clamp(c[k], 0.0, 1.0) * 255));
  return out;
}

}  // namespace c2c
