// AtomicFile: writes go to a temporary file beside the target, renamed over it on commit();
// a file that was not committed is removed, so a failed write never leaves a partial output.
#pragma once

#include <filesystem>
#include <fstream>

namespace c2c::io {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // For writers that open the file themselves by name (OCCT's STEP writer).
  const std::filesystem::path& temp_path() const { return temp_; }
  // A binary stream on the temporary file, opened on first use.
  std::ofstream& stream();
  // Flushes, checks for write errors and renames onto the target; throws c2c::Error on failure.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace c2c::io
