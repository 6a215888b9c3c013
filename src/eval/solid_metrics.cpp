#include "c2c/eval/solid_metrics.h"

#include <cmath>

#include "c2c/synth/sample_model.h"

namespace c2c::eval {

SolidMetrics compare_solids(const Shape& model, const Shape& result, std::size_t samples) {
  SolidMetrics m;
  const ShapeSummary ms = model.summary(), rs = result.summary();
  m.valid = rs.valid;
  m.closed = rs.closed && rs.solids > 0;
  m.faces = rs.faces;
  m.model_faces = ms.faces;
  m.face_ratio = ms.faces > 0 ? double(rs.faces) / ms.faces : 0;
  m.volume_error = ms.volume > 0 && rs.volume > 0 ? std::abs(rs.volume - ms.volume) / ms.volume : 1;
  const auto sa = synth::sample_model(model, {.points = samples, .seed = 11});
  const auto sb = synth::sample_model(result, {.points = samples, .seed = 12});
  m.distance = two_sided_distance(sa.cloud.positions, sb.cloud.positions, sa.truth.diagonal,
                                  sa.cloud.normals, sb.cloud.normals);
  return m;
}

}  // namespace c2c::eval
