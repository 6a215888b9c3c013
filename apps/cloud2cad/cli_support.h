// What every cloud2cad subcommand shares: global flags, terminal progress, messages, reading a
// scan with the common reader flags, and the rule that outputs never overwrite without --force.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "c2c/core/point_cloud.h"
#include "c2c/core/progress.h"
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

// Throws c2c::Error(kExists) when one of `outs` (empty paths are not asked for) exists and force
// is false, or is one of the inputs (whatever force says); kUsage when two of them name one file;
// kIo when a folder is missing.
void check_outputs(const std::vector<std::filesystem::path>& outs,
                   const std::vector<std::filesystem::path>& inputs, bool force);

// Writes `text` to `path` through a temporary file (no partial file on failure).
void write_text(const std::filesystem::path& path, const std::string& text);

}  // namespace c2c::cli
