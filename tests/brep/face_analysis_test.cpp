// analyze_faces: each face's exact surface and parameters, and faces of one surface grouped.
#include "c2c/brep/face_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "c2c/synth/model_library.h"

namespace c2c {
namespace {

TEST(FaceAnalysis, KindsParametersAndGroups) {
  // A shaft with a toroidal groove: the groove splits the cylinder into two faces of one group.
  const auto faces = analyze_faces(synth::build_model("grooved_shaft"));
  std::map<SurfaceKind, int> kinds;
  std::map<int, int> group_size;
  for (const auto& f : faces) {
    ASSERT_TRUE(f.surface);
    ++kinds[kind_of(*f.surface)];
    ++group_size[f.group];
    if (const auto* t = std::get_if<Torus>(&*f.surface)) {
      // The model is built with these values (synth/model_library.cpp) and OCCT keeps its analytic
      // surfaces as given, so the 1e-9 here and for the cylinder is rounding.
      EXPECT_NEAR(t->major_radius, 11, 1e-9);
      EXPECT_NEAR(t->minor_radius, 3, 1e-9);
      EXPECT_NEAR(t->center.z(), 40, 1e-9);
    }
    if (const auto* c = std::get_if<Cylinder>(&*f.surface)) {
      EXPECT_NEAR(c->radius, 10, 1e-9);
    }
  }
  // From the construction: two cylinder faces, the groove, two end caps; the cylinder's two faces
  // are one group, so 5 faces in 4 groups.
  EXPECT_EQ(kinds[SurfaceKind::kCylinder], 2);
  EXPECT_EQ(kinds[SurfaceKind::kTorus], 1);
  EXPECT_EQ(kinds[SurfaceKind::kPlane], 2);
  EXPECT_EQ(group_size.size(), 4u);
  // Cones: the apex and the axis pointing into the nappe the face lies on.
  int cones = 0;
  for (const auto& f : analyze_faces(synth::build_model("countersink"))) {
    if (const auto* k = std::get_if<Cone>(&*f.surface)) {
      ++cones;
      // The cone as built (radius 5 at z = 7, 11 at z = 12.001) is exact up to rounding: 1e-6
      // and 1e-3 are margins, not measurements. The axis is +z; 0.999 only tells it from -z.
      EXPECT_NEAR(k->half_angle, std::atan(6.0 / 5.001), 1e-6);
      EXPECT_NEAR((k->apex - Eigen::Vector3d(30, 20, 7 - 5 * 5.001 / 6)).norm(), 0, 1e-3);
      EXPECT_GT(k->axis_dir.z(), 0.999);
    }
  }
  EXPECT_EQ(cones, 1);
}

}  // namespace
}  // namespace c2c
