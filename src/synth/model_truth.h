// Internal to synth: what every synthetic scan of a model shares before its points are made:
// the faces and groups, the volume and area, and the exact bounding box (computed on a shape
// cleaned of earlier meshes, so that results do not depend on them).
#pragma once

#include <Bnd_Box.hxx>

#include "c2c/synth/sample_model.h"

namespace c2c::synth::detail {

// Throws c2c::Error(kInput) for a model without faces.
GroundTruth model_truth(const Shape& model, Bnd_Box& box);

}  // namespace c2c::synth::detail
