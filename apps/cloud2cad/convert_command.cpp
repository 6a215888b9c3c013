// cloud2cad convert SCAN -o OUT.step [--labels L.txt] [--object-labels O.txt] [--report R.json]
// [--segments-ply S.ply] [--html R.html]:
// the primitive pipeline (pipeline/convert.h: segmentation, snapping, a closed solid or trimmed
// faces; a scene's objects each on their own), or with --faceted the seed's first milestone: the
// scan's triangles (or a triangulated range grid) as planar faces, a solid when the mesh is closed.
#include <chrono>
#include <sstream>

#include "c2c/brep/faceted.h"
#include "c2c/core/error.h"
#include "c2c/core/stopwatch.h"
#include "c2c/export/write_shape.h"
#include "c2c/io/length_unit.h"
#include "c2c/neigh/grid_mesh.h"
#include "c2c/neigh/neighborhoods.h"
#include "c2c/pipeline/convert.h"
#include "c2c/pipeline/outputs.h"
#include "commands.h"

namespace c2c::cli {

namespace {

struct ConvertArgs {
  ScanInput input;
  std::filesystem::path output, labels, object_labels, report, segments_ply, html;
  bool faceted = false;
  bool single_part = false;
  bool keep_support = false;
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
  opt.scene = !a.single_part;
  opt.keep_support = a.keep_support;
  ConvertResult r = convert_scan(cloud, opt, progress);
  r.timings.insert(r.timings.begin(), {"read", read_s});
  const report::ConversionReport rep = write_conversion(
      cloud, r, unit, a.input.path,
      {a.output, a.labels, a.report, a.segments_ply, a.html, a.object_labels, a.html_points},
      progress);
  const Segmentation& seg = r.segmentation;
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
  if (r.scene) {
    std::size_t closed = 0;
    for (const ConvertObject& o : r.objects) closed += o.closed;
    msg << "a support with " << r.objects.size() << " objects on it, " << closed
        << " of them closed solids";
    if (rep.solid.closed) msg << " (volume " << rep.solid.volume << ")";
  } else if (rep.solid.closed) {
    msg << "closed solid, volume " << rep.solid.volume;
  } else
    msg << "open faces: " << r.note;
  info(g, msg.str());
}

void run_convert(const Globals& g, const ConvertArgs& a) {
  cad_format_from_extension(a.output);  // reject a bad extension before any work
  check_outputs({a.output, a.labels, a.object_labels, a.report, a.segments_ply, a.html},
                {a.input.path}, a.force);
  Stopwatch clock;
  std::string format;
  PointCloud cloud = a.input.read(g, &format);
  const double read_s = clock.lap();
  const io::LengthUnit unit =
      a.unit.empty() ? io::infer_unit(format, cloud) : io::LengthUnit{a.unit, "given"};
  verbose(g, "coordinates in " + unit.name + ": " + unit.source);
  const ProgressFn progress = progress_bar(g);
  if (a.faceted) {
    if (!a.labels.empty() || !a.object_labels.empty() || !a.report.empty() ||
        !a.segments_ply.empty() || !a.html.empty())
      throw Error(ErrorCode::kUsage,
                  "--labels, --object-labels, --report, --segments-ply and --html need the "
                  "primitive pipeline (no --faceted)");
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
  cmd->add_option("--object-labels", a->object_labels,
                  "Write the object of every point, missing returns of a range image included "
                  "(0, 1, ...: objects; -1: the support; -2: neither)");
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
  cmd->add_flag("--single-part", a->single_part,
                "Convert the scan as one part (no search for a support and objects on it)");
  cmd->add_flag("--keep-support", a->keep_support,
                "Write a scene's support (the table) into the model as a face too");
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
  cmd->add_option(
      "--unit", a->unit,
      "Length unit of the scan's coordinates (MM, M, INCH, ...; default: PCD and LAS files "
      "and scans under 10 units across in M, others in MM)");
  cmd->callback([&g, a] { run_convert(g, *a); });
}

}  // namespace c2c::cli
