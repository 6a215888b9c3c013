// How close a produced model is to the original CAD model: validity, closure, face counts,
// volume error and the two-sided surface distance of dense area-uniform samples of both.
#pragma once
#include "c2c/brep/shape.h"
#include "c2c/eval/surface_distance.h"

namespace c2c::eval {

struct SolidMetrics {
  bool valid = false, closed = false;
  int faces = 0, model_faces = 0;  // faces above 1e-5 of the total area (no CAD slivers)
  double face_ratio = 0;           // faces / model_faces
  double volume_error = 0;         // |V - V_model| / V_model (1 when the result has no volume)
  SurfaceDistance distance;        // fractions of the model's diagonal
};

SolidMetrics compare_solids(const Shape& model, const Shape& result, std::size_t samples = 50000);

}  // namespace c2c::eval
