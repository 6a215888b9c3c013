// cloud2cad synth MODEL -o SCAN.ply: a synthetic scan of a CAD model (a STEP / IGES / BREP file,
// or the name of a part of the built-in library) with its ground truth beside it:
// SCAN.gt.txt ("face group" per point, -1 for outliers) and SCAN.gt.json (every face's kind,
// exact parameters and area, the model's volume).
#include <sstream>

#include "c2c/brep/shape.h"
#include "c2c/core/error.h"
#include "c2c/io/write_ply.h"
#include "c2c/synth/model_library.h"
#include "c2c/synth/sample_model.h"
#include "c2c/synth/truth_files.h"
#include "c2c/synth/virtual_scanner.h"
#include "commands.h"

namespace c2c::cli {

namespace {

struct SynthArgs {
  std::string model;
  std::filesystem::path output;
  std::size_t points = 100000;
  double noise = 0;
  double outliers = 0;
  std::uint64_t seed = 1;
  bool force = false;
  std::vector<std::string> views;  // "X,Y,Z" direction or "@X,Y,Z" position
  int turntable = 0;
  std::string resolution = "256,256";
  double max_incidence = 80;
  std::string sensor = "ideal";
  bool table = false;
};

Eigen::Vector3d parse_triple(const std::string& text, const std::string& option) {
  double x, y, z;
  char c1 = 0, c2 = 0;
  std::istringstream ss(text);
  if (!(ss >> x >> c1 >> y >> c2 >> z) || c1 != ',' || c2 != ',')
    throw Error(ErrorCode::kUsage, option + " expects X,Y,Z, got '" + text + "'");
  return {x, y, z};
}

std::vector<synth::ScanView> scan_views(const SynthArgs& a) {
  std::vector<synth::ScanView> views;
  if (a.turntable > 0) views = synth::turntable_views(a.turntable);
  for (const std::string& v : a.views) {
    const bool position = !v.empty() && v[0] == '@';
    const Eigen::Vector3d p = parse_triple(position ? v.substr(1) : v, "--view");
    if (!position && p.norm() == 0)
      throw Error(ErrorCode::kUsage, "--view direction must not be zero");
    views.push_back({p, position});
  }
  return views;
}

std::filesystem::path beside(const std::filesystem::path& scan, const std::string& suffix) {
  std::filesystem::path p = scan;
  p.replace_extension();
  p += suffix;
  return p;
}

Shape load_model(const std::string& model) {
  if (std::filesystem::exists(model)) return read_cad(model);
  for (const auto& m : synth::model_library())
    if (m.name == model) return synth::build_model(model);
  throw Error(
      ErrorCode::kFileNotFound,
      model + ": no such file, and no part of that name in the library (cloud2cad models --list)");
}

void run_synth(const Globals& g, const SynthArgs& a) {
  const auto gt_txt = beside(a.output, ".gt.txt"), gt_json = beside(a.output, ".gt.json");
  std::vector<std::filesystem::path> inputs;
  if (std::filesystem::exists(a.model)) inputs.push_back(a.model);
  check_outputs({a.output, gt_txt, gt_json}, inputs, a.force);
  if (a.points == 0) throw Error(ErrorCode::kUsage, "--points must be positive");
  if (a.noise < 0 || a.outliers < 0 || a.outliers >= 1)
    throw Error(ErrorCode::kUsage, "--noise must be >= 0 and --outliers in [0, 1)");
  const Shape shape = load_model(a.model);
  const std::vector<synth::ScanView> views = scan_views(a);
  synth::ModelScan scan;
  if (views.empty() && (a.sensor != "ideal" || a.table))
    throw Error(ErrorCode::kUsage, "--sensor and --table need a scanner view (--view or --views)");
  if (views.empty()) {
    scan = synth::sample_model(
        shape, {.points = a.points, .noise = a.noise, .outliers = a.outliers, .seed = a.seed});
  } else {
    const Eigen::Vector3d res = parse_triple(a.resolution + ",1", "--resolution");
    if (res.x() < 1 || res.y() < 1 || res.x() > 8192 || res.y() > 8192)
      throw Error(ErrorCode::kUsage, "--resolution must be W,H between 1 and 8192");
    scan =
        synth::scan_model(shape, views,
                          {.width = int(res.x()),
                           .height = int(res.y()),
                           .range_noise = a.noise,
                           .max_incidence_deg = a.max_incidence,
                           .sensor = a.sensor == "depth-camera" ? synth::SensorModel::kDepthCamera
                                                                : synth::SensorModel::kIdeal,
                           .table = a.table,
                           .seed = a.seed});
  }
  const synth::GroundTruth& gt = scan.truth;

  io::write_ply(a.output, scan.cloud);
  synth::write_truth(gt, {a.model, a.noise, a.outliers, a.seed, a.sensor}, gt_txt, gt_json);
  info(g, "wrote " + a.output.string() + " (" + std::to_string(scan.cloud.size()) + " points, " +
              std::to_string(gt.faces.size()) + " faces) with " + gt_txt.filename().string() +
              " and " + gt_json.filename().string());
}

}  // namespace

void add_synth_command(CLI::App& app, const Globals& g) {
  auto* cmd =
      app.add_subcommand("synth", "Make a synthetic scan of a CAD model, with ground truth");
  auto a = std::make_shared<SynthArgs>();
  cmd->add_option("model", a->model,
                  "STEP/IGES/BREP file, or a library part name (see: models --list)")
      ->required();
  cmd->add_option("-o,--output", a->output, "Scan to write (PLY)")->required();
  cmd->add_option("--points", a->points, "Number of points, outliers included")
      ->default_val(100000);
  cmd->add_option(
         "--noise", a->noise,
         "Gaussian noise sigma as a fraction of the bbox diagonal (along the ray with --view)")
      ->default_val(0);
  cmd->add_option(
      "--view", a->views,
      "Virtual range scanner view: X,Y,Z direction from the centre, or @X,Y,Z position; "
      "repeat for several views (merged)");
  cmd->add_option("--views", a->turntable, "N turntable views, 35 degrees above the horizon");
  cmd->add_option("--resolution", a->resolution, "Rays per view W,H")->default_val("256,256");
  cmd->add_option("--max-incidence", a->max_incidence,
                  "Drop returns more oblique than this (degrees)")
      ->default_val(80);
  cmd->add_option("--sensor", a->sensor,
                  "Scanner error model: ideal (Gaussian noise along the ray) or depth-camera "
                  "(Kinect-like: noise growing with depth squared, disparity terraces, a smooth "
                  "warp, mixed pixels at depth jumps, drop-outs at grazing angles)")
      ->check(CLI::IsMember({"ideal", "depth-camera"}))
      ->default_val("ideal");
  cmd->add_flag("--table", a->table, "Stand the model on a table (one more ground-truth face)");
  cmd->add_option("--outliers", a->outliers, "Fraction of points that are uniform outliers")
      ->default_val(0);
  cmd->add_option("--seed", a->seed, "Random seed")->default_val(1);
  cmd->add_flag("-f,--force", a->force, "Overwrite existing outputs");
  cmd->callback([&g, a] { run_synth(g, *a); });
}

}  // namespace c2c::cli
