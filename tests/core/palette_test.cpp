// The one palette: kinds told apart, face ids told apart from their neighbours, bytes rounded.
#include "c2c/core/palette.h"

#include <gtest/gtest.h>

#include <cmath>

namespace c2c {
namespace {

double difference(const Colour& a, const Colour& b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

TEST(Palette, KindsAndNeighbouringFacesDiffer) {
  const char* kinds[] = {"plane", "cylinder", "sphere", "cone", "torus", "bspline", "unknown"};
  for (const char* a : kinds)
    for (const char* b : kinds)
      if (a != b) {
        EXPECT_GT(difference(kind_colour(a), kind_colour(b)), 0.1) << a << " " << b;
      }
  EXPECT_EQ(kind_colour("no such kind"), kind_colour("unknown"));
  // Golden-angle hues: consecutive ids, which segmentation gives to neighbouring faces often,
  // are never alike (the hue moves by 0.382 of a turn either way).
  for (int f = 0; f < 200; ++f) EXPECT_GT(difference(face_colour(f), face_colour(f + 1)), 0.3) << f;
  EXPECT_EQ(face_colour(-1), unassigned_colour());
  EXPECT_EQ(to_rgb(face_colour(0)), (Rgb{230, 58, 58}));  // value 230/255, saturation 0.75
}

}  // namespace
}  // namespace c2c
