// Progress reporting for long steps: a callback taking a stage name and a fraction in [0, 1].
// Algorithms call it at coarse intervals; the CLI draws a bar on a terminal and nothing otherwise.
#pragma once

#include <functional>
#include <string_view>

namespace c2c {

using ProgressFn = std::function<void(std::string_view stage, double fraction)>;

inline void report_progress(const ProgressFn& fn, std::string_view stage, double fraction) {
  if (fn) fn(stage, fraction);
}

}  // namespace c2c
