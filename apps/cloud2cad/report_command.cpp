// cloud2cad report R.json --html OUT.html [--scan SCAN] [--labels L.txt] [--model M.step]:
// rebuilds the HTML report of a finished conversion from its report.json, the labels and the
// scan (and the model, when it is still there); the paths default to those report.json records.
#include "c2c/brep/tessellation.h"
#include "c2c/core/error.h"
#include "c2c/io/labels_file.h"
#include "c2c/report/conversion_report.h"
#include "c2c/report/html_report.h"
#include "commands.h"

namespace c2c::cli {

namespace {

struct ReportArgs {
  std::filesystem::path report, html, model, labels;
  ScanInput scan;
  bool force = false;
  std::size_t html_points = report::HtmlOptions{}.max_points;
};

void run_report(const Globals& g, const ReportArgs& args) {
  ReportArgs a = args;
  const report::ConversionReport rep = report::read_report(a.report);
  if (a.scan.path.empty()) a.scan.path = rep.files.scan;
  if (a.labels.empty()) a.labels = rep.files.labels;
  if (a.model.empty()) a.model = rep.files.model;
  if (a.scan.path.empty())
    throw Error(ErrorCode::kUsage,
                a.report.string() + ": records no scan file; name it with --scan");
  if (a.labels.empty())
    throw Error(ErrorCode::kUsage,
                a.report.string() + ": records no labels file; name it with --labels");
  check_outputs({a.html}, {a.report, a.scan.path, a.labels, a.model}, a.force);

  const PointCloud cloud = a.scan.read(g);
  const std::vector<int> labels = io::read_labels(a.labels);
  if (labels.size() != cloud.size())
    throw Error(ErrorCode::kFormat, a.labels.string() + ": " + std::to_string(labels.size()) +
                                        " labels for the " + std::to_string(cloud.size()) +
                                        " points of " + a.scan.path.string());

  // Residuals: each point's signed distance to its face's surface as the report gives it.
  std::vector<double> residuals(cloud.size(), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const int f = labels[i];
    if (f < -1 || f >= static_cast<int>(rep.faces.size()))
      throw Error(ErrorCode::kFormat, a.labels.string() + ": point " + std::to_string(i) +
                                          " has face " + std::to_string(f) + ", the report has " +
                                          std::to_string(rep.faces.size()));
    if (f >= 0 && rep.faces[f].surface)
      residuals[i] = signed_distance(*rep.faces[f].surface, cloud.positions[i]);
  }

  const std::string& unit = rep.files.unit;
  ShapeMesh mesh;
  std::vector<int> model_faces = rep.model_faces;
  if (!a.model.empty() && std::filesystem::exists(a.model)) {
    mesh = tessellate(read_cad(a.model, unit));
    if (static_cast<int>(model_faces.size()) != mesh.faces) {
      info(g, "warning: " + a.model.string() + " has " + std::to_string(mesh.faces) +
                  " faces, the report " + std::to_string(model_faces.size()) +
                  ": the model is shown without face ids");
      model_faces.assign(mesh.faces, -1);
    }
  } else if (!a.model.empty()) {
    info(g, "warning: " + a.model.string() + " is gone: the page shows the points only");
  }
  const report::HtmlScene scene{
      a.scan.path.filename().string(), unit, cloud.positions, labels, residuals, &mesh, model_faces,
      cloud.scanner_position()};
  write_text(a.html, report::html_report(report::report_json(rep), scene, {a.html_points}));
  info(g, "wrote " + a.html.string());
}

}  // namespace

void add_report_command(CLI::App& app, const Globals& g) {
  auto* cmd =
      app.add_subcommand("report", "Rebuild the HTML report of a conversion from its report.json");
  auto a = std::make_shared<ReportArgs>();
  cmd->add_option("report", a->report, "report.json written by convert --report")->required();
  cmd->add_option("--html", a->html, "The HTML page to write")->required();
  cmd->add_option("--scan", a->scan.path, "The scan (default: the one report.json records)");
  cmd->add_flag("--skip-bad-lines", a->scan.skip_bad_lines,
                "Text scans: skip and report unparsable lines");
  cmd->add_option("--grid", a->scan.grid, "Treat the points as a row-major W,H range grid");
  cmd->add_option("--labels", a->labels,
                  "Face id per point (default: the file report.json records)");
  cmd->add_option("--model", a->model,
                  "The model (default: the one report.json records, when it exists)");
  cmd->add_option("--html-points", a->html_points,
                  "Points the page draws at most (an even subsample)")
      ->capture_default_str();
  cmd->add_flag("-f,--force", a->force, "Overwrite the page if it exists");
  cmd->callback([&g, a] { run_report(g, *a); });
}

}  // namespace c2c::cli
