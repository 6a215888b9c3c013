// check_read_back: a closed solid is called valid only when the CAD file read back holds what was
// built (as many solids, valid, the same volume); what the file holds is recorded either way.
#include "c2c/pipeline/outputs.h"

#include <gtest/gtest.h>

#include "c2c/brep/faceted.h"
#include "c2c/export/write_shape.h"
#include "cube_mesh.h"
#include "test_util.h"

namespace c2c {
namespace {

// The report's claim for the 2 x 3 x 4 cube of cube_mesh(): one closed valid solid of volume 24.
report::SolidReport cube_claim() {
  report::SolidReport s;
  s.closed = s.valid = true;
  s.solids = 1;
  s.volume = 24;
  return s;
}

TEST(CheckReadBack, FileThatHoldsTheSolidKeepsItValid) {
  test::TempDir dir;
  const Shape cube = build_faceted(test::cube_mesh()).shape;
  for (const char* name : {"cube.step", "cube.iges", "cube.brep"}) {
    write_shape(dir / name, cube);
    report::SolidReport s = cube_claim();
    check_read_back(dir / name, "MM", s);
    ASSERT_TRUE(s.read_back) << name;
    EXPECT_TRUE(s.valid) << name << ": " << s.note;
    EXPECT_TRUE(s.note.empty()) << name << ": " << s.note;
    EXPECT_EQ(s.read_back->solids, 1) << name;
    EXPECT_EQ(s.read_back->faces, 12) << name;
    EXPECT_NEAR(s.read_back->volume, 24.0, 1e-6) << name;
  }
}

TEST(CheckReadBack, FileWithMoreSolidsOrAnotherVolumeIsNotValid) {
  test::TempDir dir;
  const Shape cube = build_faceted(test::cube_mesh()).shape;
  // Two solids where one was claimed: the cube and a copy twice its size.
  write_shape(dir / "two.step", compound_of({cube, scaled_shape(cube, 2)}));
  report::SolidReport two = cube_claim();
  check_read_back(dir / "two.step", "MM", two);
  ASSERT_TRUE(two.read_back);
  EXPECT_EQ(two.read_back->solids, 2);
  EXPECT_NEAR(two.read_back->volume, 24.0 * 9, 1e-5);
  EXPECT_FALSE(two.valid);
  EXPECT_NE(two.note.find("two.step read back holds 2 solids (1 built)"), std::string::npos)
      << two.note;
  // One solid, but not of the volume claimed.
  write_shape(dir / "big.step", scaled_shape(cube, 1.01));
  report::SolidReport big = cube_claim();
  check_read_back(dir / "big.step", "MM", big);
  EXPECT_FALSE(big.valid);
  EXPECT_NE(big.note.find("volume"), std::string::npos) << big.note;
}

TEST(CheckReadBack, InMetresToo) {
  test::TempDir dir;
  WriteShapeOptions metres;
  metres.unit = "M";
  for (const char* name : {"cube.step", "cube.iges"}) {
    write_shape(dir / name, build_faceted(test::cube_mesh()).shape, metres);
    report::SolidReport s = cube_claim();
    check_read_back(dir / name, "M", s);
    ASSERT_TRUE(s.read_back) << name;
    EXPECT_TRUE(s.valid) << name << ": " << s.note;
    EXPECT_NEAR(s.read_back->volume, 24.0, 1e-6) << name;
  }
}

// A file the reader refuses is no error of the conversion, which has its outputs still to write:
// the solid is not called valid, and the note says why.
TEST(CheckReadBack, UnreadableFileIsNotValidAndNoError) {
  test::TempDir dir;
  const auto path = test::write_file(dir / "broken.step", "ISO-10303-21;\nnot a step file\n");
  report::SolidReport s = cube_claim();
  EXPECT_NO_THROW(check_read_back(path, "MM", s));
  EXPECT_FALSE(s.valid);
  EXPECT_FALSE(s.read_back);
  EXPECT_NE(s.note.find("broken.step could not be read back"), std::string::npos) << s.note;
}

TEST(CheckReadBack, OpenShellsAndStlAreNotReadBack) {
  test::TempDir dir;
  const Shape cube = build_faceted(test::cube_mesh()).shape;
  write_shape(dir / "cube.step", cube);
  report::SolidReport open = cube_claim();
  open.closed = false;
  check_read_back(dir / "cube.step", "MM", open);
  EXPECT_FALSE(open.read_back);
  write_shape(dir / "cube.stl", cube);
  report::SolidReport stl = cube_claim();
  check_read_back(dir / "cube.stl", "MM", stl);
  EXPECT_FALSE(stl.read_back);
  EXPECT_TRUE(stl.valid);
}

}  // namespace
}  // namespace c2c
