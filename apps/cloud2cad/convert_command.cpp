// cloud2cad convert SCAN -o OUT.step [--labels L.txt] [--report R.json] [--segments-ply S.ply]
// [--html R.html]:
// the primitive pipeline (pipeline/convert.h: segmentation, snapping, a closed solid or trimmed
// faces), or with --faceted the seed's first milestone: the scan's triangles (or a triangulated
// range grid) as planar faces, a solid when the mesh is closed.
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "c2c/brep/faceted.h"
#include "c2c/brep/tessellation.h"
#include "c2c/core/error.h"
#include "c2c/core/palette.h"
#include "c2c/core/stopwatch.h"
#include "c2c/export/write_shape.h"
#include "c2c/io/labels_file.h"
#include "c2c/io/length_unit.h"
#include "c2c/io/write_ply.h"
#include "c2c/neigh/grid_mesh.h"
#include "c2c/neigh/neighborhoods.h"
#include "c2c/pipeline/convert.h"
#include "c2c/report/html_report.h"
#include "c2c/report/scan_hints.h"
#include "commands.h"

namespace c2c::cli {

namespace {

struct ConvertArgs {
  ScanInput input;
  std::filesystem::path output, labels, report, segments_ply, html;
  bool faceted = false;
  bool force = false;
  bool reestimate_normals = false;
  bool use_color = false;
  bool no_snap = false;
  bool no_solid = false;
  double time_limit = 0;
  std::size_t coarse_points = SegmentOptions{}.coarse_points;
  std::size_t html_points = report::HtmlOptions{}.max_points;
  std::string unit;  // empty: inferred (io::infer_unit)
};

void run_faceted(const Globals& g, const ConvertArgs& a, const io::LengthUnit& unit,
                 PointCloud cloud, const ProgressFn& progress) {
  if (!cloud.is_mesh() && cloud.grid) {
    cloud.triangles = triangulate_grid(cloud, grid_graph(cloud));
    verbose(g, "triangulated the " + std::to_string(cloud.grid->width) + " x " +
                   std::to_string(cloud.grid->height) +
                   " grid: " + std::to_string(cloud.triangles.size()) + " triangles");
  }
  const FacetedResult result = build_faceted(cloud, progress);
  WriteShapeOptions options;
  options.unit = unit.name;
  write_shape(a.output, result.shape, options, progress);
  info(g, "wrote " + a.output.string() + ": " + std::to_string(result.faces) + " faces, " +
              (result.solid ? "closed solid" : "open shell") +
              (result.skipped_degenerate ? ", " + std::to_string(result.skipped_degenerate) +
                                               " degenerate triangles skipped"
                                         : ""));
}

void run_primitives(const Globals& g, const ConvertArgs& a, const io::LengthUnit& unit,
                    const PointCloud& cloud, const ProgressFn& progress, double read_s) {
  ConvertOptions opt;
  opt.segment.time_limit_s = a.time_limit;
  opt.segment.coarse_points = a.coarse_points;
  opt.reestimate_normals = a.reestimate_normals;
  opt.segment.use_color = a.use_color;
  if (a.use_color && !cloud.has_colors())
    info(g, "note: the scan has no colours; --use-color changes nothing");
  opt.snap = !a.no_snap;
  opt.solid = !a.no_solid;
  ConvertResult r = convert_scan(cloud, opt, progress);
  r.timings.insert(r.timings.begin(), {"read", read_s});
  Stopwatch clock;
  const report::ConversionReport rep0 = conversion_report(r);
  WriteShapeOptions wopt;
  wopt.unit = unit.name;
  for (int id : r.model_face_ids) {
    const bool known =
        id >= 0 && id < static_cast<int>(rep0.faces.size()) && rep0.faces[id].surface;
    wopt.face_names.push_back(
        "F" + std::to_string(id) + " " +
        (known ? kind_name(kind_of(*rep0.faces[id].surface)) : std::string("unknown")) +
        (known && rep0.faces[id].inferred ? " (inferred)" : ""));
  }
  write_shape(a.output, r.model, wopt, progress);
  r.timings.emplace_back("export", clock.lap());
  const Segmentation& seg = r.segmentation;
  if (!a.labels.empty()) io::write_labels(a.labels, seg.labels);
  if (!a.segments_ply.empty()) {
    PointCloud s;
    s.positions = cloud.positions;
    s.normals = r.normals;
    s.grid = cloud.grid;
    s.colors.reserve(cloud.size());
    auto& face = s.attributes["face"];
    for (int l : seg.labels) {
      face.push_back(l);
      s.colors.push_back(to_rgb(face_colour(l)));
    }
    s.attributes["residual"] = seg.residuals;
    io::write_ply(a.segments_ply, s);
  }
  report::ConversionReport rep = conversion_report(r);
  // Absolute paths, so that the report finds its files from anywhere ("-", standard input, stays).
  auto absolute = [](const std::filesystem::path& p) {
    return p.empty() || p == "-" ? p.string() : std::filesystem::absolute(p).string();
  };
  rep.files = {absolute(a.input.path), absolute(a.output), absolute(a.labels), unit.name,
               unit.source};
  if (!a.report.empty() || !a.html.empty()) {
    const ShapeMesh mesh = tessellate(r.model);
    rep.rescan =
        report::scan_hints(cloud.positions, seg.labels, seg.residuals, rep, mesh, r.model_face_ids);
    const nlohmann::json json = report::report_json(rep);
    if (!a.report.empty()) write_text(a.report, json.dump(2) + "\n");
    if (!a.html.empty()) {
      const report::HtmlScene scene{a.input.path.filename().string(),
                                    unit.name,
                                    cloud.positions,
                                    seg.labels,
                                    seg.residuals,
                                    &mesh,
                                    r.model_face_ids,
                                    cloud.scanner_position()};
      write_text(a.html, report::html_report(json, scene, {a.html_points}));
    }
  }
  std::size_t assigned = 0, unknown = 0, unknown_faces = 0;
  for (int l : seg.labels) {
    assigned += l >= 0;
    unknown += l >= 0 && !seg.faces[l].surface;
  }
  for (const SegmentFace& f : seg.faces) unknown_faces += !f.surface;
  const auto percent = [&](std::size_t n) {
    return 100 * n / std::max<std::size_t>(1, cloud.size());
  };
  std::ostringstream msg;
  msg << "wrote " << a.output.string() << ": " << seg.faces.size() << " faces from " << cloud.size()
      << " points (" << percent(assigned) << "% assigned";
  if (unknown_faces > 0)
    msg << ", " << percent(unknown) << "% in " << unknown_faces << " unknown regions";
  msg << "), " << r.relations.size() << " relations snapped, ";
  if (rep.solid.closed)
    msg << "closed solid, volume " << rep.solid.volume;
  else
    msg << "open faces: " << r.note;
  info(g, msg.str());
}

void run_convert(const Globals& g, const ConvertArgs& a) {
  cad_format_from_extension(a.output);  // reject a bad extension before any work
  check_outputs({a.output, a.labels, a.report, a.segments_ply, a.html}, {a.input.path}, a.force);
  Stopwatch clock;
  std::string format;
  PointCloud cloud = a.input.read(g, &format);
  const double read_s = clock.lap();
  const io::LengthUnit unit =
      a.unit.empty() ? io::infer_unit(format, cloud) : io::LengthUnit{a.unit, "given"};
  verbose(g, "coordinates in " + unit.name + ": " + unit.source);
  const ProgressFn progress = progress_bar(g);
  if (a.faceted) {
    if (!a.labels.empty() || !a.report.empty() || !a.segments_ply.empty() || !a.html.empty())
      throw Error(ErrorCode::kUsage,
                  "--labels, --report, --segments-ply and --html need the primitive pipeline (no "
                  "--faceted)");
    run_faceted(g, a, unit, std::move(cloud), progress);
  } else {
    run_primitives(g, a, unit, cloud, progress, read_s);
  }
}

}  // namespace

void add_convert_command(CLI::App& app, const Globals& g) {
  auto* cmd = app.add_subcommand("convert", "Convert a scan into a CAD model");
  auto a = std::make_shared<ConvertArgs>();
  a->input.add_to(*cmd);
  cmd->add_option("-o,--output", a->output, "Output model: .step/.stp, .iges/.igs, .brep or .stl")
      ->required();
  cmd->add_option(
      "--labels", a->labels,
      "Write the face id of every point (-1: unassigned; unknown regions are faces too)");
  cmd->add_option("--report", a->report, "Write report.json (faces, parameters, errors, timings)");
  cmd->add_option("--segments-ply", a->segments_ply,
                  "Write the points with face id, residual and colour");
  cmd->add_option("--html", a->html,
                  "Write the HTML report: 3D view, face table, where to scan more");
  cmd->add_option("--html-points", a->html_points,
                  "Points the HTML report draws at most (an even subsample)")
      ->capture_default_str();
  cmd->add_flag("--faceted", a->faceted, "Keep the scan's triangles as planar faces");
  cmd->add_flag("--no-snap", a->no_snap,
                "Keep the fitted surfaces as they are (no relation snapping)");
  cmd->add_flag("--no-solid", a->no_solid, "Write trimmed faces only (no closed solid)");
  cmd->add_flag("--reestimate-normals", a->reestimate_normals, "Ignore normals the scan carries");
  cmd->add_flag("--use-color", a->use_color,
                "Let colour edges stop region growth and keep faces of different colour apart "
                "(scans with colours)");
  cmd->add_option(
      "--time-limit", a->time_limit,
      "Seconds for segmentation; snapping and the solid get what is left (0: no limit)");
  cmd->add_option(
         "--coarse-points", a->coarse_points,
         "Scans of over twice this many points are segmented on an even subsample of this many, "
         "the labels then settled on every point (0: segment every point)")
      ->capture_default_str();
  cmd->add_flag("-f,--force", a->force, "Overwrite the output files if they exist");
  cmd->add_option("--unit", a->unit,
                  "Length unit of the scan's coordinates (MM, M, INCH, ...; default: PCD files "
                  "and scans under 10 units across in M, others in MM)");
  cmd->callback([&g, a] { run_convert(g, *a); });
}

}  // namespace c2c::cli
