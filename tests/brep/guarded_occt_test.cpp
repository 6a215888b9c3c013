// OCCT operations run in a forked child: a crash, a hang or a throw there comes back as a
// reason, never as the caller's crash or hang; a result comes back whole, with its face history.
#include "guarded_occt.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <BRepGProp.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <GProp_GProps.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <set>

namespace c2c::occt {
namespace {

struct Box {
  TopoDS_Shape shape = BRepPrimAPI_MakeBox(1, 2, 3).Shape();
  std::vector<TopoDS_Shape> faces;
  Box() {
    TopTools_IndexedMapOfShape map;
    TopExp::MapShapes(shape, TopAbs_FACE, map);
    for (int i = 1; i <= map.Extent(); ++i) faces.push_back(map(i));
  }
};

double volume(const TopoDS_Shape& s) {
  GProp_GProps g;
  BRepGProp::VolumeProperties(s, g);
  return g.Mass();
}

TEST(GuardedOcct, ResultAndFaceHistoryComeBack) {
  const Box box;
  const Operation same = [](const TopoDS_Shape& s, const std::vector<TopoDS_Shape>& faces) {
    Images r{s, {}};
    for (std::size_t k = 0; k < faces.size(); ++k)
      r.images.emplace_back(faces[k], static_cast<int>(k));
    return r;
  };
  std::string why;
  const auto r = run_guarded("identity", same, box.shape, box.faces, 30, why);
  ASSERT_TRUE(r) << why;
  // A 1 x 2 x 3 box with integer corners comes back exact: 1e-9 here and below is rounding.
  EXPECT_NEAR(volume(r->shape), 6.0, 1e-9);
  ASSERT_EQ(r->images.size(), 6u);
  std::set<int> seen;
  for (const auto& [face, k] : r->images) {
    seen.insert(k);
    GProp_GProps a, b;  // each image is the face it names
    BRepGProp::SurfaceProperties(face, a);
    BRepGProp::SurfaceProperties(box.faces[k], b);
    EXPECT_NEAR(a.Mass(), b.Mass(), 1e-9);
    EXPECT_NEAR((a.CentreOfMass().XYZ() - b.CentreOfMass().XYZ()).Modulus(), 0, 1e-9);
  }
  EXPECT_EQ(seen.size(), 6u);
}

TEST(GuardedOcct, CrashIsReportedNotFatal) {  // ShapeFix_Shape overflowing its stack, say
  const Box box;
  const Operation crash = [](const TopoDS_Shape&, const std::vector<TopoDS_Shape>&) -> Images {
    raise(SIGSEGV);
    return {};
  };
  std::string why;
  EXPECT_FALSE(run_guarded("the repair", crash, box.shape, box.faces, 30, why));
  EXPECT_EQ(why, "the repair crashed (signal 11)");
}

TEST(GuardedOcct, HangIsCutAtItsTimeLimit) {
  const Box box;
  const Operation hang = [](const TopoDS_Shape& s, const std::vector<TopoDS_Shape>&) {
    sleep(30);
    return Images{s, {}};
  };
  std::string why;
  EXPECT_FALSE(run_guarded("the unify", hang, box.shape, box.faces, 0.2, why));
  EXPECT_EQ(why, "the unify ran past its 0.2 s");
}

TEST(GuardedOcct, ThrowIsReported) {
  const Box box;
  const Operation fail = [](const TopoDS_Shape&, const std::vector<TopoDS_Shape>&) -> Images {
    throw Standard_Failure("no");
  };
  std::string why;
  EXPECT_FALSE(run_guarded("the repair", fail, box.shape, box.faces, 30, why));
  EXPECT_EQ(why, "the repair failed: no");  // what the failure said comes back
}

TEST(GuardedOcct, ShapeFixKeepsAValidSolidAndItsFaces) {
  const Box box;
  std::string why;
  const auto r = fix_shape(box.shape, box.faces, 30, why);
  ASSERT_TRUE(r) << why;
  // Exact up to rounding: ShapeFix has nothing to change on a valid box.
  EXPECT_NEAR(volume(r->shape), 6.0, 1e-9);
  std::set<int> seen;
  for (const auto& [face, k] : r->images) seen.insert(k);
  EXPECT_EQ(seen.size(), 6u);
}

}  // namespace
}  // namespace c2c::occt
