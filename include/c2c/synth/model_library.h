// The test-part library: deterministic CAD models built with OpenCASCADE in the spirit of the
// seed's Figure 8 (blocks with holes, counterbores, bosses, slots, chamfers, fillets, domes,
// revolved and grooved shafts, pipes and elbows, a doorknob, a wrench, near-tangent and
// perpendicular faces). Millimetres.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "c2c/brep/shape.h"

namespace c2c::synth {

struct ModelInfo {
  std::string name;
  std::string description;
};

const std::vector<ModelInfo>& model_library();

// Throws c2c::Error(kUsage) for a name that is not in the library.
Shape build_model(const std::string& name);

// Writes every model as DIR/NAME.step; returns the paths written.
std::vector<std::filesystem::path> write_model_library(const std::filesystem::path& dir);

}  // namespace c2c::synth
