// What every cloud2cad subcommand shares: global flags, terminal progress, messages, reading a
// scan with the common reader flags; the rule that outputs never overwrite without --force
// (io/atomic_file.h).
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "c2c/core/point_cloud.h"
#include "c2c/core/progress.h"
#include "c2c/io/atomic_file.h"
#include "c2c/io/read_options.h"

namespace c2c::cli {

struct Globals {
  int threads = 0;  // 0: all cores
  bool quiet = false;
  bool verbose = false;
};

// Reader flags shared by the commands that take a scan.
struct ScanInput {
  std::filesystem::path path;
  bool skip_bad_lines = false;
  std::string grid;  // "W,H"
  void add_to(CLI::App& cmd);
  // The scan; `format`, when given, receives ReadReport::format.
  PointCloud read(const Globals& g, std::string* format = nullptr) const;
};

// A progress callback that draws a bar on stderr when it is a terminal and says nothing
// otherwise (or with --quiet).
ProgressFn progress_bar(const Globals& g);

void info(const Globals& g, const std::string& message);     // shown unless --quiet
void verbose(const Globals& g, const std::string& message);  // shown with --verbose

using io::check_outputs;
using io::write_text;

}  // namespace c2c::cli
