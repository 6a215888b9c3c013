// cloud2cad index DIR -o LIBRARY: describes every STEP/IGES/BREP model under DIR for model
// search (retrieve/model_index.h). An existing LIBRARY is brought up to date: only models whose
// files changed are read again.
#include "c2c/core/stopwatch.h"
#include "c2c/retrieve/model_index.h"
#include "commands.h"

namespace c2c::cli {

namespace {

struct IndexArgs {
  std::filesystem::path dir, output;
};

void run_index(const Globals& g, const IndexArgs& a) {
  Stopwatch clock;
  retrieve::ModelIndex index;
  const retrieve::IndexUpdate u = retrieve::index_folder(index, a.dir, a.output, progress_bar(g));
  const double s = clock.lap();
  const int read = u.added + u.updated;
  info(g, "indexed " + std::to_string(index.models.size()) + " models into " + a.output.string() +
              ": " + std::to_string(u.added) + " added, " + std::to_string(u.updated) +
              " updated, " + std::to_string(u.unchanged) + " unchanged, " +
              std::to_string(u.removed) + " removed, " + std::to_string(u.failed) +
              " unreadable; " + std::to_string(s) + " s" +
              (read ? " (" + std::to_string(s / read) + " s per model read)" : std::string()));
  for (const auto& m : index.models)
    if (!m.error.empty()) verbose(g, "  skipped " + m.path + ": " + m.error);
}

}  // namespace

void add_index_command(CLI::App& app, const Globals& g) {
  auto* cmd = app.add_subcommand(
      "index", "Index a folder of CAD models (STEP, IGES, BREP) for model search");
  auto a = std::make_shared<IndexArgs>();
  cmd->add_option("dir", a->dir, "Folder of models (searched recursively, symbolic links followed)")
      ->required();
  cmd->add_option("-o,--output", a->output, "The index file (updated when it exists)")->required();
  cmd->callback([&g, a] { run_index(g, *a); });
}

}  // namespace c2c::cli
