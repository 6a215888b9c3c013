// cloud2cad eval: scores a result against the ground truth of a synthetic scan. Segmentation
// (labels + report faces against SCAN.gt.txt / SCAN.gt.json) and, given the original model and the
// produced solid, solid metrics (validity, closure, face-count ratio, volume error, two-sided
// surface distance). JSON with --json, else a one-line summary.
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "c2c/core/error.h"
#include "c2c/eval/segmentation_metrics.h"
#include "c2c/eval/solid_metrics.h"
#include "c2c/io/labels_file.h"
#include "c2c/report/conversion_report.h"
#include "c2c/synth/model_library.h"
#include "c2c/synth/sample_model.h"
#include "c2c/synth/truth_files.h"
#include "commands.h"

namespace c2c::cli {

namespace {

struct EvalArgs {
  std::filesystem::path truth, truth_json, labels, report, model, solid;
  bool json = false;
};

void run_eval(const Globals& g, const EvalArgs& a) {
  std::filesystem::path truth_json = a.truth_json;
  if (truth_json.empty()) {
    std::string s = a.truth.string();
    if (s.ends_with(".gt.txt")) s = s.substr(0, s.size() - 7) + ".gt.json";
    truth_json = s;
  }
  const synth::GroundTruth gt = synth::read_truth(a.truth, truth_json);
  eval::Labelled truth, pred;
  truth.labels = gt.group;
  for (const FaceInfo& f : gt.faces) {
    truth.surfaces[f.group] = f.surface;
    if (!f.surface) truth.free_form.insert(f.group);  // typed bspline
  }
  const double diagonal = gt.diagonal;
  pred.labels = io::read_labels(a.labels);
  std::string unit = "MM";  // the scan's, which the solids are compared in
  if (!a.report.empty()) {
    const report::ConversionReport rep = report::read_report(a.report);
    unit = rep.files.unit;
    for (std::size_t f = 0; f < rep.faces.size(); ++f)
      pred.surfaces[static_cast<int>(f)] = rep.faces[f].surface;
  }
  const eval::SegmentationMetrics m = eval::evaluate_segmentation(truth, pred, diagonal);
  nlohmann::json out = {{"mean_iou", m.mean_iou},
                        {"weighted_iou", m.weighted_iou},
                        {"type_accuracy", m.type_accuracy},
                        {"coverage", m.coverage},
                        {"segments_per_group", m.segments_per_group},
                        {"groups", m.groups},
                        {"segments", m.segments},
                        {"matched", m.matched},
                        {"confusion", m.confusion},
                        {"radius_error", m.radius_error},
                        {"axis_error", m.axis_error},
                        {"position_error", m.position_error}};
  std::ostringstream line;
  line << "IoU " << m.mean_iou << ", type accuracy " << m.type_accuracy << ", coverage "
       << m.coverage << ", segments per group " << m.segments_per_group;
  if (!a.solid.empty()) {
    if (a.model.empty())
      throw Error(ErrorCode::kUsage, "--solid needs --model (the original CAD model)");
    const Shape model = std::filesystem::exists(a.model) ? read_cad(a.model, unit)
                                                         : synth::build_model(a.model.string());
    const eval::SolidMetrics sm = eval::compare_solids(model, read_cad(a.solid, unit));
    out["solid"] = {
        {"valid", sm.valid},
        {"closed", sm.closed},
        {"faces", sm.faces},
        {"model_faces", sm.model_faces},
        {"face_ratio", sm.face_ratio},
        {"volume_error", sm.volume_error},
        {"distance",
         {{"mean", sm.distance.mean}, {"p95", sm.distance.p95}, {"max", sm.distance.max}}}};
    line << "; solid " << (sm.valid ? "valid" : "INVALID") << (sm.closed ? " closed" : " open")
         << ", faces " << sm.faces << "/" << sm.model_faces << ", volume error " << sm.volume_error
         << ", distance p95 " << sm.distance.p95;
  }
  if (a.json)
    std::cout << out.dump(2) << '\n';
  else
    std::cout << line.str() << '\n';
  verbose(g, "evaluated " + std::to_string(truth.labels.size()) + " points");
}

}  // namespace

void add_eval_command(CLI::App& app, const Globals& g) {
  auto* cmd =
      app.add_subcommand("eval", "Score a result against the ground truth of a synthetic scan");
  auto a = std::make_shared<EvalArgs>();
  cmd->add_option("--truth", a->truth, "SCAN.gt.txt written by cloud2cad synth")->required();
  cmd->add_option("--truth-json", a->truth_json, "SCAN.gt.json (default: beside --truth)");
  cmd->add_option("--labels", a->labels, "Predicted labels: one face id per point, -1 unassigned")
      ->required();
  cmd->add_option("--report", a->report, "report.json of the result (face kinds and parameters)");
  cmd->add_option("--model", a->model,
                  "Original CAD model (file or library part) for solid metrics");
  cmd->add_option("--solid", a->solid, "Produced solid (STEP/IGES/BREP) for solid metrics");
  cmd->add_flag("--json", a->json, "Print every metric as JSON");
  cmd->callback([&g, a] { run_eval(g, *a); });
}

}  // namespace c2c::cli
