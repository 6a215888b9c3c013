// cloud2cad convert SCAN -o OUT.step --faceted: a scan mesh (or an organised grid, triangulated)
// becomes a faceted shell, or a solid when closed, written as STEP, IGES, BREP or STL.
#include <iostream>

#include "c2c/brep/faceted.h"
#include "c2c/core/error.h"
#include "c2c/export/write_shape.h"
#include "c2c/neigh/grid_mesh.h"
#include "c2c/neigh/neighborhoods.h"
#include "commands.h"

namespace c2c::cli {

namespace {

struct ConvertArgs {
  ScanInput input;
  std::filesystem::path output;
  bool faceted = false;
  bool force = false;
  std::string unit = "MM";
};

void run_convert(const Globals& g, const ConvertArgs& a) {
  if (!a.faceted)
    throw Error(ErrorCode::kUsage,
                "convert: only --faceted is available in this version (the scan's triangles as "
                "planar faces); surface fitting and segmentation come with the fitting and "
                "segmentation milestones");
  cad_format_from_extension(a.output);  // reject a bad extension before any work
  check_output(a.output, {a.input.path}, a.force);
  PointCloud cloud = a.input.read(g);
  const ProgressFn progress = progress_bar(g);
  if (!cloud.is_mesh() && cloud.grid) {
    cloud.triangles = triangulate_grid(cloud, grid_graph(cloud));
    verbose(g, "triangulated the " + std::to_string(cloud.grid->width) + " x " +
                   std::to_string(cloud.grid->height) + " grid: " +
                   std::to_string(cloud.triangles.size()) + " triangles");
  }
  const FacetedResult result = build_faceted(cloud, progress);
  WriteShapeOptions options;
  options.unit = a.unit;
  write_shape(a.output, result.shape, options, progress);
  info(g, "wrote " + a.output.string() + ": " + std::to_string(result.faces) + " faces, " +
              (result.solid ? "closed solid" : "open shell") +
              (result.skipped_degenerate
                   ? ", " + std::to_string(result.skipped_degenerate) + " degenerate triangles skipped"
                   : ""));
}

}  // namespace

void add_convert_command(CLI::App& app, const Globals& g) {
  auto* cmd = app.add_subcommand("convert", "Convert a scan into a CAD model");
  auto a = std::make_shared<ConvertArgs>();
  a->input.add_to(*cmd);
  cmd->add_option("-o,--output", a->output, "Output model: .step/.stp, .iges/.igs, .brep or .stl")
      ->required();
  cmd->add_flag("--faceted", a->faceted, "Keep the scan's triangles as planar faces");
  cmd->add_flag("-f,--force", a->force, "Overwrite the output file if it exists");
  cmd->add_option("--unit", a->unit, "Length unit of the scan's coordinates (MM, M, INCH, ...)")
      ->default_val("MM");
  cmd->callback([&g, a] { run_convert(g, *a); });
}

}  // namespace c2c::cli
