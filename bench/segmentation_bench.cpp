// Segmentation benchmark on synthetic scans of the model library with ground truth: cloud2cad
// against CGAL's Efficient RANSAC (Schnabel et al. 2007: planes, spheres, cylinders, cones,
// tori), both given positions only so that each estimates its own normals as on a real scan.
// Prints, per scan setting, mean IoU, type accuracy, coverage, segments per group and seconds.
//
//   segmentation_bench [--points N] [--models a,b,...] [--speed-points N] [--systems 012]
//   [--no-speed]
//                      [--settings uniform:0.002,3view:0,kinect:0.004]
//   (systems: 0 cloud2cad, 1 CGAL, 2 CGAL without the torus factory, 3 the bound of labelling each
//   point with its nearest true face; settings: sampling and noise as a fraction of the
//   diagonal: uniform sampling, three views of the ideal scanner, or one view of the depth-camera
//   sensor model (synth/virtual_scanner.h) with the part on a table, whose top is one more true
//   face; by default uniform and 3view at 0, 0.002 and 0.01 and kinect at 0.004; every scan's
//   figures go to stderr)
//
// CGAL's one parameter setting for the whole set, scaled to each model's bbox diagonal d:
// jet normals over k = 18 neighbours, MST orientation over k = 18, then Efficient RANSAC with
// epsilon = 0.006 d (three sigma at the middle noise level of 0.2% d), cluster_epsilon = 0.015 d,
// normal_threshold = 0.85 (32 degrees), min_points = 0.5% of the points, probability = 0.05.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Shape_detection/Efficient_RANSAC.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/mst_orient_normals.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "c2c/eval/segmentation_metrics.h"
#include "c2c/neigh/knn_index.h"
#include "c2c/pipeline/convert.h"
#include "c2c/synth/model_library.h"
#include "c2c/synth/sample_model.h"
#include "c2c/synth/virtual_scanner.h"

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
// Point, normal, and index in the scan (MST orientation reorders the points).
using Pwn = std::tuple<Kernel::Point_3, Kernel::Vector_3, std::size_t>;
using PointMap = CGAL::Nth_of_tuple_property_map<0, Pwn>;
using NormalMap = CGAL::Nth_of_tuple_property_map<1, Pwn>;
using Traits =
    CGAL::Shape_detection::Efficient_RANSAC_traits<Kernel, std::vector<Pwn>, PointMap, NormalMap>;
using Ransac = CGAL::Shape_detection::Efficient_RANSAC<Traits>;
namespace sd = CGAL::Shape_detection;

Eigen::Vector3d vec(const Kernel::Point_3& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d vec(const Kernel::Vector_3& v) { return {v.x(), v.y(), v.z()}; }

std::optional<c2c::Surface> to_surface(const sd::Shape_base<Traits>* s) {
  if (auto* p = dynamic_cast<const sd::Plane<Traits>*>(s)) {
    const Eigen::Vector3d n = vec(p->plane_normal()).normalized();
    return c2c::Plane{-p->d() * n, n};
  }
  if (auto* c = dynamic_cast<const sd::Cylinder<Traits>*>(s))
    return c2c::Cylinder{vec(c->axis().point()), vec(c->axis().to_vector()).normalized(),
                         c->radius()};
  if (auto* c = dynamic_cast<const sd::Sphere<Traits>*>(s))
    return c2c::Sphere{vec(c->center()), c->radius()};
  if (auto* c = dynamic_cast<const sd::Cone<Traits>*>(s))
    return c2c::Cone{vec(c->apex()), vec(c->axis()).normalized(), c->angle()};
  if (auto* c = dynamic_cast<const sd::Torus<Traits>*>(s))
    return c2c::Torus{vec(c->center()), vec(c->axis()).normalized(), c->major_radius(),
                      c->minor_radius()};
  return std::nullopt;
}

struct Timed {
  c2c::eval::Labelled labels;
  double normals_s = 0, orient_s = 0, detect_s = 0;
  std::vector<Eigen::Vector3d> normals;  // cloud2cad's, oriented
  double total() const { return normals_s + orient_s + detect_s; }
};

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CGAL's pipeline: jet normals, MST orientation, Efficient RANSAC; or, with `given` normals,
// Efficient RANSAC alone on them.
Timed run_cgal(const std::vector<Eigen::Vector3d>& positions, double diagonal, bool tori,
               const std::vector<Eigen::Vector3d>* given = nullptr) {
  Timed out;
  std::vector<Pwn> pts(positions.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d g = given ? (*given)[i] : Eigen::Vector3d::Zero();
    const Kernel::Vector_3 n(g.x(), g.y(), g.z());
    pts[i] = {Kernel::Point_3(positions[i].x(), positions[i].y(), positions[i].z()), n, i};
  }
  const auto params = CGAL::parameters::point_map(PointMap()).normal_map(NormalMap());
  auto t0 = std::chrono::steady_clock::now();
  if (!given) {
    CGAL::jet_estimate_normals<CGAL::Parallel_if_available_tag>(pts, 18, params);
    out.normals_s = since(t0);
    t0 = std::chrono::steady_clock::now();
    CGAL::mst_orient_normals(pts, 18, params);
    out.orient_s = since(t0);
    t0 = std::chrono::steady_clock::now();
  }
  Ransac ransac;
  ransac.set_input(pts);
  ransac.add_shape_factory<sd::Plane<Traits>>();
  ransac.add_shape_factory<sd::Sphere<Traits>>();
  ransac.add_shape_factory<sd::Cylinder<Traits>>();
  ransac.add_shape_factory<sd::Cone<Traits>>();
  if (tori) ransac.add_shape_factory<sd::Torus<Traits>>();
  Ransac::Parameters p;
  p.probability = 0.05;
  p.min_points = std::max<std::size_t>(10, positions.size() / 200);
  p.epsilon = 0.006 * diagonal;
  p.cluster_epsilon = 0.015 * diagonal;
  p.normal_threshold = 0.85;
  ransac.detect(p);
  out.detect_s = since(t0);
  out.labels.labels.assign(positions.size(), -1);
  int id = 0;
  for (const auto& shape : ransac.shapes()) {
    for (std::size_t k : shape->indices_of_assigned_points())
      out.labels.labels[std::get<2>(pts[k])] = id;
    out.labels.surfaces[id] = to_surface(shape.get());
    ++id;
  }
  return out;
}

// cloud2cad from positions only, as `convert` runs it up to the segmentation (neighbourhoods,
// scan statistics, PCA normals oriented by MST, segmentation; then only the faces' trimmed
// patches, no snapping or solid).
Timed run_c2c(const std::vector<Eigen::Vector3d>& positions) {
  Timed out;
  c2c::PointCloud cloud;
  cloud.positions = positions;
  c2c::ConvertOptions options;
  options.snap = false;
  options.solid = false;
  const c2c::ConvertResult r = c2c::convert_scan(cloud, options);
  for (const auto& [stage, s] : r.timings) {
    if (stage == "neighbourhoods") out.normals_s += s;
    if (stage == "normals") out.orient_s += s;
    if (stage == "segmentation") out.detect_s += s;
  }
  out.labels.labels = r.segmentation.labels;
  out.normals = r.normals;
  for (std::size_t f = 0; f < r.segmentation.faces.size(); ++f)
    out.labels.surfaces[int(f)] = r.segmentation.faces[f].surface;
  return out;
}

// A bound, not a system: each point labelled with the true face nearest to it (the face of the
// nearest point of a noise-free sample ten times as dense), with the true surfaces. Under
// isotropic noise no segmentation can place points much better; where faces lie within a few
// noise sigmas of each other (a 6-mm plate at 1% of a 150-mm diagonal) it shows what is left.
c2c::eval::Labelled nearest_true_face(const c2c::Shape& model, const c2c::synth::ModelScan& scan,
                                      std::size_t seed) {
  const auto dense =
      c2c::synth::sample_model(model, {.points = 10 * scan.cloud.size(), .noise = 0, .seed = seed});
  const c2c::KnnIndex index(dense.cloud.positions);
  c2c::eval::Labelled out;
  out.labels.resize(scan.cloud.size());
  std::vector<c2c::Neighbor> nn;
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    index.nearest(scan.cloud.positions[i], 1, nn);
    out.labels[i] = dense.truth.group[nn[0].id];
  }
  for (const auto& f : scan.truth.faces) out.surfaces[f.group] = f.surface;
  return out;
}

c2c::eval::Labelled truth_of(const c2c::synth::GroundTruth& gt) {
  c2c::eval::Labelled t;
  t.labels = gt.group;
  for (const auto& f : gt.faces) t.surfaces[f.group] = f.surface;
  return t;
}

// About `points` returns: the ideal scanner's three views hit with about 40% of their rays, the
// depth camera's one view (the table fills what the part does not) with about 80%.
c2c::synth::ModelScan make_scan(const c2c::Shape& model, const std::string& kind, double noise,
                                std::size_t points, std::uint64_t seed) {
  if (kind == "uniform")
    return c2c::synth::sample_model(model, {.points = points, .noise = noise, .seed = seed});
  const bool camera = kind == "kinect";
  const int res = static_cast<int>(std::sqrt(double(points) / (camera ? 0.8 : 3 * 0.4)));
  return c2c::synth::scan_model(
      model, c2c::synth::turntable_views(camera ? 1 : 3),
      {.width = res,
       .height = res,
       .range_noise = noise,
       .sensor = camera ? c2c::synth::SensorModel::kDepthCamera : c2c::synth::SensorModel::kIdeal,
       .table = camera,
       .seed = seed});
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t points = 100000, speed_points = 1000000;
  std::vector<std::string> models;
  const char* names[] = {"cloud2cad", "CGAL Efficient RANSAC",
                         "CGAL Efficient RANSAC without the torus factory",
                         "bound: nearest true face"};
  std::vector<int> systems = {0, 1, 2, 3};
  std::vector<std::pair<std::string, double>> settings;  // (uniform, 3view or kinect; noise)
  for (const char* kind : {"uniform", "3view"})
    for (double noise : {0.0, 0.002, 0.01}) settings.push_back({kind, noise});
  settings.push_back({"kinect", 0.004});
  bool speed = true;
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--no-speed")) speed = false;
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--systems")) {
      systems.clear();
      for (const char* c = argv[i + 1]; *c; ++c)
        if (*c >= '0' && *c <= '3') systems.push_back(*c - '0');
    }
    if (!std::strcmp(argv[i], "--points")) points = std::stoul(argv[i + 1]);
    if (!std::strcmp(argv[i], "--speed-points")) speed_points = std::stoul(argv[i + 1]);
    if (!std::strcmp(argv[i], "--settings")) {
      settings.clear();
      std::stringstream ss(argv[i + 1]);
      for (std::string item; std::getline(ss, item, ',');) {
        const auto colon = item.find(':');
        const std::string kind = item.substr(0, colon);
        if ((kind != "uniform" && kind != "3view" && kind != "kinect") ||
            colon == std::string::npos) {
          std::cerr << "--settings: '" << item
                    << "' is not uniform:NOISE, 3view:NOISE or kinect:NOISE\n";
          return 2;
        }
        settings.push_back({kind, std::stod(item.substr(colon + 1))});
      }
    }
    if (!std::strcmp(argv[i], "--models")) {
      std::stringstream ss(argv[i + 1]);
      for (std::string m; std::getline(ss, m, ',');) models.push_back(m);
    }
  }
  if (models.empty())
    for (const auto& m : c2c::synth::model_library()) models.push_back(m.name);

  std::cout << "| scans | system | mean IoU | type accuracy | coverage | segments per group | "
               "seconds per scan | ratio of seconds |\n"
               "|---|---|---|---|---|---|---|---|\n";
  const std::map<std::string, std::string> titles = {
      {"uniform", "uniform"}, {"3view", "3-view scanner"}, {"kinect", "depth camera on a table"}};
  for (const auto& [kind, noise] : settings) {
    for (int system : systems) {
      if (system == 3 && kind == "kinect") continue;  // the bound knows the part's faces, no table
      const bool tori = system == 1;
      double iou = 0, type = 0, cov = 0, seg = 0, secs = 0, count = 0;
      for (std::size_t m = 0; m < models.size(); ++m) {
        const c2c::Shape model = c2c::synth::build_model(models[m]);
        const auto scan = make_scan(model, kind, noise, points, 1 + m);
        count += double(scan.cloud.size());
        Timed r;
        if (system == 0)
          r = run_c2c(scan.cloud.positions);
        else if (system == 3)
          r.labels = nearest_true_face(model, scan, 1000 + m);
        else
          r = run_cgal(scan.cloud.positions, scan.truth.diagonal, tori);
        // Normals, orientation and detection, for both (cloud2cad's patches are left out).
        const double stage_s = r.normals_s + r.orient_s + r.detect_s;
        secs += stage_s;
        const auto e =
            c2c::eval::evaluate_segmentation(truth_of(scan.truth), r.labels, scan.truth.diagonal);
        iou += e.mean_iou;
        type += e.type_accuracy;
        cov += e.coverage;
        seg += e.segments_per_group;
        std::cerr << models[m] << " " << kind << " noise " << noise << " " << names[system]
                  << ": IoU " << e.mean_iou << " type " << e.type_accuracy << " coverage "
                  << e.coverage << " seg/group " << e.segments_per_group << " " << stage_s
                  << " s\n";
      }
      const double k = double(models.size());
      std::cout << std::setprecision(3) << "| " << models.size() << " models, " << titles.at(kind)
                << ", noise " << noise * 100 << "%, "
                << std::lround(count / double(models.size()) / 1000) << "k points | "
                << names[system] << " | " << iou / k << " | " << type / k << " | " << cov / k
                << " | " << seg / k << " | " << secs / k << " | |\n";
    }
  }
  if (!speed) return 0;
  // Speed on one large scan, both systems in turn three times: medians of each stage, and
  // Efficient RANSAC once more on cloud2cad's normals (detection given the same normals).
  const auto big = c2c::synth::sample_model(c2c::synth::build_model("flange"),
                                            {.points = speed_points, .noise = 0.002, .seed = 7});
  std::vector<double> cgal_normals, cgal_orient, cgal_detect, cgal_total, cgal_on_ours;
  std::vector<double> ours_normals, ours_orient, ours_detect, ours_total;
  double ours_iou = 0, cgal_iou = 0;
  for (int run = 0; run < 3; ++run) {
    const Timed c = run_c2c(big.cloud.positions);
    ours_normals.push_back(c.normals_s);
    ours_orient.push_back(c.orient_s);
    ours_detect.push_back(c.detect_s);
    ours_total.push_back(c.total());
    ours_iou = c2c::eval::evaluate_segmentation(truth_of(big.truth), c.labels, big.truth.diagonal)
                   .mean_iou;
    const Timed g = run_cgal(big.cloud.positions, big.truth.diagonal, true);
    cgal_normals.push_back(g.normals_s);
    cgal_orient.push_back(g.orient_s);
    cgal_detect.push_back(g.detect_s);
    cgal_total.push_back(g.total());
    cgal_iou = c2c::eval::evaluate_segmentation(truth_of(big.truth), g.labels, big.truth.diagonal)
                   .mean_iou;
    cgal_on_ours.push_back(
        run_cgal(big.cloud.positions, big.truth.diagonal, true, &c.normals).detect_s);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::cout
      << std::setprecision(3) << "\n"
      << speed_points / 1000
      << "k-point scan (flange, noise 0.2%), positions to labels, medians of 3 runs in turn:\n"
      << "| system | normals | orientation | detection | total | mean IoU "
         "|\n|---|---|---|---|---|---|\n"
      << "| cloud2cad | " << median(ours_normals) << " s (neighbourhoods and PCA) | "
      << median(ours_orient) << " s | " << median(ours_detect) << " s | " << median(ours_total)
      << " s | " << ours_iou << " |\n"
      << "| CGAL | " << median(cgal_normals) << " s (jet) | " << median(cgal_orient) << " s | "
      << median(cgal_detect) << " s | " << median(cgal_total) << " s | " << cgal_iou << " |\n"
      << "| CGAL Efficient RANSAC on cloud2cad's normals | | | " << median(cgal_on_ours)
      << " s | | |\n"
      << "CGAL / cloud2cad: total " << median(cgal_total) / median(ours_total) << "x, detection "
      << median(cgal_detect) / median(ours_detect) << "x (on the same normals "
      << median(cgal_on_ours) / median(ours_detect) << "x)\n";
  return 0;
}
