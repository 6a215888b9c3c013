// A time limit as a moment: a stage given seconds asks whether they have passed and what is left
// of them, and stages after it share what an earlier limit left. Every time limit of cloud2cad
// (the options' *time_limit_s fields: seconds, 0 for none) is kept by one of these.
#pragma once
#include <algorithm>
#include <chrono>
#include <limits>

namespace c2c {

class Deadline {
 public:
  Deadline() = default;  // none: never passes

  // `seconds` from now; 0 or less has passed already.
  static Deadline after(double seconds) {
    Deadline d;
    d.limited_ = true;
    d.end_ = std::chrono::steady_clock::now() +
             std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                 std::chrono::duration<double>(std::max(seconds, 0.0)));
    return d;
  }
  // A time-limit option's: `seconds` from now, or none for 0 or less.
  static Deadline limit(double seconds) { return seconds > 0 ? after(seconds) : Deadline(); }

  bool limited() const { return limited_; }
  bool passed() const { return limited_ && std::chrono::steady_clock::now() > end_; }
  // Seconds left (negative once passed); infinity without a limit.
  double seconds_left() const {
    if (!limited_) return std::numeric_limits<double>::infinity();
    return std::chrono::duration<double>(end_ - std::chrono::steady_clock::now()).count();
  }
  // What is left as a time-limit option for a later stage: at least `floor` seconds while
  // limited (a stage always gets a moment), 0 (none) without a limit.
  double option_left(double floor) const { return limited_ ? std::max(floor, seconds_left()) : 0; }

 private:
  std::chrono::steady_clock::time_point end_{};
  bool limited_ = false;
};

}  // namespace c2c
