// geom_surface: given a face's points, a curved surface's seam lies where the points leave the
// widest angle free, so that the points' parameters form one interval; surface_uv inverts it.
#include "occt_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace c2c {
namespace {

constexpr double kPi = std::numbers::pi;

// Points on a quarter of a cylinder about z (radius 5), from angle `start`, over height 10.
std::vector<Eigen::Vector3d> quarter_arc(double start) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i <= 90; ++i)
    for (double z : {0.0, 10.0}) {
      const double a = start + i * (kPi / 2) / 90;
      pts.emplace_back(5 * std::cos(a), 5 * std::sin(a), z);
    }
  return pts;
}

TEST(GeomSurface, SeamInTheWidestAngleThePointsLeave) {
  const Cylinder c{{0, 0, 0}, {0, 0, 1}, 5.0};
  // Quarter arcs starting anywhere round the axis: the parameters span a quarter turn in one
  // piece, the seam (u = 0) three eighths of a turn away from either end.
  for (double start = 0; start < 2 * kPi; start += kPi / 7) {
    const auto pts = quarter_arc(start);
    const Handle(Geom_Surface) g = occt::geom_surface(c, pts);
    double lo = 1e300, hi = -1e300;
    for (const auto& p : pts) {
      double u, v;
      occt::surface_uv(c, g, p, u, v);
      lo = std::min(lo, u);
      hi = std::max(hi, u);
      gp_Pnt q = g->Value(u, v);
      EXPECT_NEAR(q.Distance(occt::pnt(p)), 0, 1e-9);
    }
    EXPECT_NEAR(hi - lo, kPi / 2, 1e-9) << "start " << start;
    EXPECT_NEAR(lo, 3 * kPi / 4, 1e-9) << "start " << start;
  }
}

}  // namespace
}  // namespace c2c
