#include "cli_support.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <sstream>

#include "c2c/core/error.h"
#include "c2c/io/read_scan.h"

namespace c2c::cli {

void ScanInput::add_to(CLI::App& cmd) {
  cmd.add_option(
         "scan", path,
         "Scan file: PLY, PCD, LAS, XYZ/PTS/CSV/TXT, OFF, OBJ or STL (- for standard input)")
      ->required();
  cmd.add_flag("--skip-bad-lines", skip_bad_lines,
               "In text scans, skip lines that do not parse (each is reported) instead of failing");
  cmd.add_option("--grid", grid,
                 "Treat the points as a row-major range grid W,H (missing returns: NaN or 0 0 0)");
}

PointCloud ScanInput::read(const Globals& g, std::string* format) const {
  io::ReadOptions options;
  options.skip_bad_lines = skip_bad_lines;
  if (!grid.empty()) {
    int w = 0, h = 0;
    char comma = 0;
    if (std::sscanf(grid.c_str(), "%d%c%d", &w, &comma, &h) != 3 ||
        (comma != ',' && comma != 'x') || w <= 0 || h <= 0)
      throw Error(ErrorCode::kUsage,
                  "--grid expects W,H with positive integers, got '" + grid + "'");
    options.grid = io::GridSize{w, h};
  }
  io::ReadReport report;
  PointCloud cloud = io::read_scan(path, options, &report);
  if (format) *format = report.format;
  for (const std::string& w : report.warnings) info(g, "warning: " + w);
  if (report.skipped_lines > report.warnings.size())
    info(g, "warning: " + std::to_string(report.skipped_lines) + " lines skipped in all");
  verbose(g, path.string() + ": " + report.format + ", " + std::to_string(cloud.size()) +
                 " points" +
                 (report.missing_returns
                      ? ", " + std::to_string(report.missing_returns) + " missing returns"
                      : ""));
  return cloud;
}

ProgressFn progress_bar(const Globals& g) {
  if (g.quiet || !::isatty(STDERR_FILENO)) return {};
  struct State {
    std::mutex mutex;
    std::string stage;
    int shown = -1;
  };
  auto state = std::make_shared<State>();
  return [state](std::string_view stage, double fraction) {
    std::lock_guard lock(state->mutex);
    const int pct = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100);
    if (stage == state->stage && pct == state->shown) return;
    if (stage != state->stage && !state->stage.empty()) std::fputc('\n', stderr);
    state->stage = std::string(stage);
    state->shown = pct;
    constexpr int kWidth = 30;
    const int filled = pct * kWidth / 100;
    std::fprintf(stderr, "\r%-12.12s [%.*s%*s] %3d%%", state->stage.c_str(), filled,
                 "##############################", kWidth - filled, "", pct);
    if (pct >= 100) {
      std::fputc('\n', stderr);
      state->stage.clear();
    }
    std::fflush(stderr);
  };
}

void info(const Globals& g, const std::string& message) {
  if (!g.quiet) std::cerr << message << '\n';
}

void verbose(const Globals& g, const std::string& message) {
  if (g.verbose && !g.quiet) std::cerr << message << '\n';
}

}  // namespace c2c::cli
