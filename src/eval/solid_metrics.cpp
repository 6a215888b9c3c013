#include "c2c/eval/solid_metrics.h"

#include <cmath>

#include "c2c/brep/face_analysis.h"
#include "c2c/core/error.h"
#include "c2c/synth/sample_model.h"

namespace c2c::eval {

namespace {

// Faces below this fraction of the total area are CAD slivers no scan can show (the cone
// pocket's 1-micron tip disk): face counts leave them out.
constexpr double kSliver = 1e-5;

int faces_above(const Shape& s, double area) {
  int n = 0;
  for (const FaceInfo& f : analyze_faces(s)) n += f.area >= area;
  return n;
}

}  // namespace

SolidMetrics compare_solids(const Shape& model, const Shape& result, std::size_t samples) {
  SolidMetrics m;
  const ShapeSummary ms = model.summary(), rs = result.summary();
  const int model_faces = faces_above(model, kSliver * ms.area),
            result_faces = faces_above(result, kSliver * rs.area);
  m.valid = rs.valid;
  m.closed = rs.closed && rs.solids > 0;
  m.faces = result_faces;
  m.model_faces = model_faces;
  m.face_ratio = model_faces > 0 ? double(result_faces) / model_faces : 0;
  m.volume_error = ms.volume > 0 && rs.volume > 0 ? std::abs(rs.volume - ms.volume) / ms.volume : 1;
  if (rs.faces == 0 || !(rs.area > 0)) {  // nothing to sample: as far as can be
    m.distance = {1, 1, 1};
    return m;
  }
  const auto sa = synth::sample_model(model, {.points = samples, .seed = 11});
  try {
    const auto sb = synth::sample_model(result, {.points = samples, .seed = 12});
    m.distance = two_sided_distance(sa.cloud.positions, sb.cloud.positions, sa.truth.diagonal,
                                    sa.cloud.normals, sb.cloud.normals);
  } catch (const Error&) {
    m.distance = {1, 1,
                  1};  // a result OCCT cannot even sample (degenerate faces) is as far as can be
  }
  return m;
}

}  // namespace c2c::eval
