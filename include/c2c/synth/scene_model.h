// Synthetic scenes, as the seed's two cinderblocks: library parts standing side by side in a row
// on the plane z = 0 (their lowest points on it, where a table put under them by the virtual
// scanner stands), as one compound whose faces are the parts' faces in the parts' order.
#pragma once

#include <string>
#include <vector>

#include "c2c/brep/shape.h"

namespace c2c::synth {

struct SceneModel {
  Shape shape;                    // the compound of the placed parts, in order
  std::vector<Shape> parts;       // each placed part on its own
  std::vector<int> part_of_face;  // per face of `shape` (TopExp order): its part
};

// `names` from the model library, placed along x with `gap` between neighbouring bounding boxes
// (a fraction of the largest part's diagonal; 0: boxes touching), centred on y = 0. Throws
// c2c::Error(kUsage) for a name not in the library, kInput for no names.
SceneModel build_scene(const std::vector<std::string>& names, double gap = 0.15);

}  // namespace c2c::synth
