#include "c2c/synth/virtual_scanner.h"

#include <Bnd_Box.hxx>
#include <Eigen/Geometry>
#include <IntCurvesFace_ShapeIntersector.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Face.hxx>
#include <gp_Lin.hxx>
#include <numbers>
#include <random>

#include "c2c/core/error.h"
#include "model_truth.h"
#include "occt_shape.h"

namespace c2c::synth {

std::vector<ScanView> turntable_views(int n) {
  std::vector<ScanView> views;
  const double elevation = 35 * std::numbers::pi / 180;
  for (int i = 0; i < n; ++i) {
    const double az = (30 + 360.0 * i / n) * std::numbers::pi / 180;
    views.push_back({Eigen::Vector3d(std::cos(elevation) * std::cos(az),
                                     std::cos(elevation) * std::sin(az), std::sin(elevation)),
                     false});
  }
  return views;
}

ModelScan scan_model(const Shape& model, const std::vector<ScanView>& views,
                     const ScannerOptions& options) {
  const TopoDS_Shape& shape = model.impl().shape;
  ModelScan scan;
  GroundTruth& gt = scan.truth;
  try {
    Bnd_Box box;
    gt = detail::model_truth(model, box);
    double x0, y0, z0, x1, y1, z1;
    box.Get(x0, y0, z0, x1, y1, z1);
    const Eigen::Vector3d centre((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2);
    const double radius = gt.diagonal / 2;

    TopTools_IndexedMapOfShape faces;
    TopExp::MapShapes(shape, TopAbs_FACE, faces);
    IntCurvesFace_ShapeIntersector caster;
    caster.Load(shape, 1e-9 * gt.diagonal);
    std::mt19937_64 rng(options.seed);
    std::normal_distribution<double> noise(
        0, 1);  // scaled where drawn: a sigma of 0 is no distribution
    const double cos_limit = std::cos(options.max_incidence_deg * std::numbers::pi / 180);
    PointCloud& cloud = scan.cloud;
    if (views.size() == 1) cloud.grid = GridShape{options.width, options.height, {}};

    for (const ScanView& view : views) {
      const Eigen::Vector3d eye =
          view.is_position ? view.where
                           : Eigen::Vector3d(centre + 2.5 * gt.diagonal * view.where.normalized());
      const Eigen::Vector3d forward = (centre - eye).normalized();
      // Image axes: right and down, with "up" as close to +z as the view allows.
      const Eigen::Vector3d up_hint =
          std::abs(forward.z()) > 0.99 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d right = forward.cross(up_hint).normalized();
      const Eigen::Vector3d down = forward.cross(right);
      const double dist = (centre - eye).norm();
      const double half = std::tan(std::asin(std::min(1.0, radius / dist)));  // half field of view
      if (views.size() == 1) cloud.sensor_origin = eye;
      for (int row = 0; row < options.height; ++row)
        for (int col = 0; col < options.width; ++col) {
          const double sx = (2.0 * (col + 0.5) / options.width - 1) * half;
          const double sy = (2.0 * (row + 0.5) / options.height - 1) * half;
          const Eigen::Vector3d dir = (forward + sx * right + sy * down).normalized();
          caster.PerformNearest(
              gp_Lin(gp_Pnt(eye.x(), eye.y(), eye.z()), gp_Dir(dir.x(), dir.y(), dir.z())), 0,
              10 * gt.diagonal);
          if (!caster.IsDone() || caster.NbPnt() < 1) continue;
          const int face = faces.FindIndex(caster.Face(1)) - 1;
          if (face < 0) continue;
          const gp_Pnt h = caster.Pnt(1);
          Eigen::Vector3d hit(h.X(), h.Y(), h.Z());
          Eigen::Vector3d n = -dir;
          if (gt.faces[face].surface) {
            n = surface_normal(*gt.faces[face].surface, hit);
            if (n.dot(dir) > 0) n = -n;  // first hits see the outside
          }
          if (-n.dot(dir) < cos_limit) continue;  // grazing: no return
          if (options.range_noise > 0) hit += options.range_noise * gt.diagonal * noise(rng) * dir;
          cloud.positions.push_back(hit);
          cloud.normals.push_back(n);
          if (cloud.grid) cloud.grid->pixel.push_back(row * options.width + col);
          gt.face.push_back(face);
          gt.group.push_back(gt.faces[face].group);
        }
    }
  } catch (const Standard_Failure& f) {
    throw Error(ErrorCode::kInternal,
                std::string("virtual scanner: OpenCASCADE failed: ") + f.GetMessageString());
  }
  if (scan.cloud.empty()) throw Error(ErrorCode::kInput, "virtual scanner: no ray hit the model");
  return scan;
}

}  // namespace c2c::synth
