// A model written in metres reads back in metres when asked, and in millimetres by default:
// what `cloud2cad report` relies on to draw a model beside its scan.
#include <gtest/gtest.h>

#include "c2c/export/write_shape.h"
#include "c2c/synth/model_library.h"
#include "test_util.h"

namespace c2c {
namespace {

TEST(ReadCad, ConvertsToTheUnitAsked) {
  test::TempDir dir;
  const Shape block = synth::build_model("block");  // 60 x 40 x 20
  const double volume = block.summary().volume;
  for (const char* ext : {".step", ".iges"}) {
    SCOPED_TRACE(ext);
    const auto path = dir / (std::string("block_in_metres") + ext);
    WriteShapeOptions opt;
    opt.unit = "M";
    write_shape(path, block, opt);
    // A block's volume is exact up to rounding in either unit; 1e-6 relative covers the reals
    // as the file prints them, and a wrong unit would miss by a factor 1e3 or more.
    EXPECT_NEAR(read_cad(path, "M").summary().volume, volume, 1e-6 * volume);
    EXPECT_NEAR(read_cad(path).summary().volume, 1e9 * volume, 1e3 * volume);
  }
  // Files in millimetres written after those: no unit of an earlier file in this process carries
  // over (OCCT's writer keeps its parameters between files).
  for (const char* ext : {".step", ".iges"}) {
    SCOPED_TRACE(ext);
    const auto path = dir / (std::string("block_in_mm") + ext);
    write_shape(path, block);
    // As above: exact up to the printed reals; a leftover unit would be off by 1e3 or 1e9.
    EXPECT_NEAR(read_cad(path).summary().volume, volume, 1e-6 * volume);
  }
}

}  // namespace
}  // namespace c2c
