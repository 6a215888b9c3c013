#include "c2c/synth/virtual_scanner.h"

#include <Bnd_Box.hxx>
#include <Eigen/Geometry>
#include <IntCurvesFace_ShapeIntersector.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Face.hxx>
#include <gp_Lin.hxx>
#include <limits>
#include <numbers>
#include <optional>
#include <random>

#include "c2c/core/error.h"
#include "model_truth.h"
#include "occt_shape.h"
#include "sensor_model.h"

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

namespace {

// The nearest hit of `ray` from `eye` on the model or the table, as a return (nullopt: none, or
// too grazing to return).
struct Caster {
  IntCurvesFace_ShapeIntersector model;
  TopTools_IndexedMapOfShape faces;
  const GroundTruth* truth = nullptr;
  std::optional<Plane> table;  // with its half-width about its point
  double table_half = 0;
  double cos_limit = 0;

  std::optional<detail::Return> cast(const Eigen::Vector3d& eye, const Eigen::Vector3d& ray) {
    const double range = 10 * truth->diagonal;
    model.PerformNearest(
        gp_Lin(gp_Pnt(eye.x(), eye.y(), eye.z()), gp_Dir(ray.x(), ray.y(), ray.z())), 0, range);
    double t = std::numeric_limits<double>::infinity();
    detail::Return r;
    if (model.IsDone() && model.NbPnt() >= 1) {
      r.face = faces.FindIndex(model.Face(1)) - 1;
      const gp_Pnt h = model.Pnt(1);
      r.point = Eigen::Vector3d(h.X(), h.Y(), h.Z());
      r.normal = -ray;
      if (r.face >= 0 && truth->faces[r.face].surface)
        r.normal = surface_normal(*truth->faces[r.face].surface, r.point);
      t = model.WParameter(1);
    }
    if (table && ray.dot(table->normal) != 0) {  // a table blocks rays from either side
      const double tt = (table->point - eye).dot(table->normal) / ray.dot(table->normal);
      const Eigen::Vector3d p = eye + tt * ray;
      const Eigen::Vector3d off = p - table->point;
      // Ties go to the table: the part's bottom face lies in it (to the caster's tolerance).
      if (tt > 0 && tt < t + 1e-7 * truth->diagonal && std::abs(off.x()) <= table_half &&
          std::abs(off.y()) <= table_half) {
        t = tt;
        r = {p, table->normal, truth->support, 1};
      }
    }
    if (!std::isfinite(t) || r.face < 0) return std::nullopt;  // nothing, or no face of ours
    if (r.normal.dot(ray) > 0) r.normal = -r.normal;           // first hits see the outside
    r.cos_incidence = -r.normal.dot(ray);
    if (r.cos_incidence < cos_limit) return std::nullopt;  // grazing: no return
    return r;
  }
};

}  // namespace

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

    Caster caster;
    TopExp::MapShapes(shape, TopAbs_FACE, caster.faces);
    caster.model.Load(shape, 1e-9 * gt.diagonal);
    caster.truth = &gt;
    caster.cos_limit = std::cos(options.max_incidence_deg * std::numbers::pi / 180);
    if (options.table) {
      int group = 0;
      for (const FaceInfo& f : gt.faces) group = std::max(group, f.group + 1);
      const Plane top{Eigen::Vector3d(centre.x(), centre.y(), z0), Eigen::Vector3d::UnitZ()};
      gt.support = static_cast<int>(gt.faces.size());
      gt.faces.push_back({gt.support, top, 4 * gt.diagonal * gt.diagonal, group});
      caster.table = top;
      caster.table_half = gt.diagonal;
    }
    std::mt19937_64 rng(options.seed);
    std::normal_distribution<double> unit(0, 1);  // scaled where drawn: sigma 0 is none
    PointCloud& cloud = scan.cloud;
    if (views.size() == 1) cloud.grid = GridShape{options.width, options.height, {}};

    for (const ScanView& view : views) {
      detail::ViewImage im;
      im.width = options.width;
      im.height = options.height;
      im.eye = view.is_position
                   ? view.where
                   : Eigen::Vector3d(centre + 2.5 * gt.diagonal * view.where.normalized());
      im.forward = (centre - im.eye).normalized();
      im.centre_depth = (centre - im.eye).norm();
      im.half_fov = std::tan(std::asin(std::min(1.0, radius / im.centre_depth)));
      im.pixels.resize(std::size_t(im.width) * im.height);
      for (int row = 0; row < im.height; ++row)
        for (int col = 0; col < im.width; ++col)
          im.pixels[row * im.width + col] = caster.cast(im.eye, im.ray(row, col));
      const double sigma = options.range_noise * gt.diagonal;
      if (options.sensor == SensorModel::kDepthCamera)
        detail::apply_depth_camera(im, sigma, options, rng);
      else
        detail::apply_ideal(im, sigma, rng, unit);
      if (views.size() == 1) cloud.sensor_origin = im.eye;
      for (int i = 0; i < im.width * im.height; ++i) {
        const auto& p = im.pixels[i];
        if (!p) continue;
        cloud.positions.push_back(p->point);
        cloud.normals.push_back(p->normal);
        if (cloud.grid) cloud.grid->pixel.push_back(i);
        gt.face.push_back(p->face);
        gt.group.push_back(p->face >= 0 ? gt.faces[p->face].group : -1);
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
