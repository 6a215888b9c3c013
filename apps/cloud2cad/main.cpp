// cloud2cad: range scans of manufactured objects to CAD solid models.
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>
#include <memory>

#include "c2c/core/error.h"
#include "commands.h"

namespace {

int exit_code(c2c::ErrorCode code) {
  switch (code) {
    case c2c::ErrorCode::kUsage:
      return 2;
    case c2c::ErrorCode::kFileNotFound:
      return 3;
    case c2c::ErrorCode::kFormat:
      return 4;
    case c2c::ErrorCode::kInput:
      return 5;
    case c2c::ErrorCode::kExists:
      return 6;
    case c2c::ErrorCode::kIo:
      return 7;
    case c2c::ErrorCode::kInternal:
      return 70;
  }
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  // Past the file size limit (ulimit -f) a write fails with EFBIG and the output is refused
  // (exit 7, nothing left under its name) instead of the process being killed.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"cloud2cad: turn range scans of manufactured objects into CAD solid models"};
  app.require_subcommand(1);
  app.fallthrough();  // global flags may follow the subcommand
  app.set_version_flag("--version", "cloud2cad 0.1.0");
  c2c::cli::Globals g;
  app.add_option("--threads", g.threads, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("-q,--quiet", g.quiet, "Print nothing but results and errors");
  app.add_flag("-v,--verbose", g.verbose, "Print details of each step");
  std::unique_ptr<tbb::global_control> threads;
  app.parse_complete_callback([&] {
    if (g.threads > 0)
      threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      static_cast<std::size_t>(g.threads));
  });
  c2c::cli::add_info_command(app, g);
  c2c::cli::add_convert_command(app, g);
  c2c::cli::add_fit_command(app, g);
  c2c::cli::add_synth_command(app, g);
  c2c::cli::add_models_command(app, g);
  c2c::cli::add_eval_command(app, g);
  c2c::cli::add_report_command(app, g);
  c2c::cli::add_index_command(app, g);
  c2c::cli::add_search_command(app, g);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message (or the help); its own exit codes (105-109) become the usage code.
    return app.exit(e) == 0 ? 0 : exit_code(c2c::ErrorCode::kUsage);
  } catch (const c2c::Error& e) {
    std::cerr << "cloud2cad: error: " << e.what() << '\n';
    return exit_code(e.code());
  } catch (const std::bad_alloc&) {
    std::cerr << "cloud2cad: error: out of memory\n";
    return 70;
  } catch (const std::exception& e) {
    std::cerr << "cloud2cad: internal error: " << e.what() << '\n';
    return 70;
  }
  std::cout.flush();  // a redirected standard output that could not be written is an I/O failure
  if (!std::cout) {
    std::cerr << "cloud2cad: error: writing standard output failed\n";
    return exit_code(c2c::ErrorCode::kIo);
  }
  return 0;
}
