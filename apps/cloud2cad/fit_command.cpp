// cloud2cad fit SCAN: one surface through all the points of a scan (a region a user cut out, as
// in FreeCAD's "fit cylinder"), printed as a face of the report schema.
#include <iomanip>
#include <iostream>
#include <sstream>

#include "c2c/fit/surface_json.h"
#include "c2c/pipeline/fit_points.h"
#include "commands.h"

namespace c2c::cli {

namespace {

struct FitArgs {
  ScanInput input;
  FitPointsOptions fit;
  bool json = false;
};

void run_fit(const Globals& g, const FitArgs& a) {
  const FitPointsResult fit = fit_points(a.input.read(g), a.fit, a.input.path.string());
  if (a.json) {
    std::cout << fit_json(fit, a.fit).dump(2) << '\n';
    return;
  }
  const FitResult& best = fit.selection.best;
  std::ostringstream os;
  os << std::setprecision(8);
  os << "type        " << kind_name(kind_of(best.surface)) << '\n';
  const nlohmann::json params = surface_params_json(best.surface);
  for (const auto& [name, v] : params.items())
    os << std::left << std::setw(12) << name << " " << v.dump() << '\n';
  os << "points      " << best.residuals.size() << '\n'
     << "rms         " << best.rms << "  (scan noise " << fit.stats.noise << ")\n"
     << "max_error   " << best.max_error << '\n';
  for (const auto& [name, v] : best.std_errors) os << "std_error   " << name << " " << v << '\n';
  std::cout << os.str();
}

}  // namespace

void add_fit_command(CLI::App& app, const Globals& g) {
  auto* cmd = app.add_subcommand("fit",
                                 "Fit one surface to all points of a scan and print its "
                                 "CAD parameters");
  auto a = std::make_shared<FitArgs>();
  a->input.add_to(*cmd);
  cmd->add_option("--kind", a->fit.kind,
                  "Surface kind, or auto to choose the simplest that explains the data")
      ->check(CLI::IsMember({"auto", "plane", "sphere", "cylinder", "cone", "torus"}))
      ->default_val("auto");
  cmd->add_option(
         "--method", a->fit.method,
         "geometric (type-specific + Levenberg-Marquardt), seed-svd (the seed's reduced-basis "
         "SVD, Pratt basis), seed-svd-simple, or taubin")
      ->check(CLI::IsMember({"geometric", "seed-svd", "seed-svd-simple", "taubin"}))
      ->default_val("geometric");
  cmd->add_flag("--robust", a->fit.robust,
                "Huber loss at twice the scan noise (outliers in the region)");
  cmd->add_flag("--json", a->json, "Print JSON (the report schema's face) instead of text");
  cmd->callback([&g, a] { run_fit(g, *a); });
}

}  // namespace c2c::cli
