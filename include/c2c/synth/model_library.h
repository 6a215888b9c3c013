// The test-part library: deterministic CAD models built with OpenCASCADE in the spirit of the
// seed's Figure 8 (blocks with holes, counterbores, bosses, slots, chamfers, fillets, domes,
// revolved and grooved shafts, pipes and elbows, a doorknob, a wrench, near-tangent and
// perpendicular faces), and free-form parts (a panel, a knob, a bottle, a blade, a variable-radius
// blend, a swept duct), and a tier of plates with patterns of holes, pockets and bosses of 10 to
// 400 faces. Millimetres.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "c2c/brep/shape.h"

namespace c2c::synth {

struct ModelInfo {
  std::string name;
  std::string description;
  // Has free-form faces (B-spline, swept): a lofted shoulder, a blend of varying radius, a
  // height-field top; their ground truth is typed bspline without params.
  bool free_form = false;
  // In the tier of 10 to 400 faces (issue 23): a pattern of one feature on a plate; the stages'
  // cost against the face count is measured on it. After the other parts in the list.
  bool complex = false;
};

const std::vector<ModelInfo>& model_library();

// Throws c2c::Error(kUsage) for a name that is not in the library.
Shape build_model(const std::string& name);

// Writes every model as DIR/NAME.step; returns the paths written.
std::vector<std::filesystem::path> write_model_library(const std::filesystem::path& dir);

}  // namespace c2c::synth
