// Output files: AtomicFile writes to a temporary file beside the target, renamed over it on
// commit(); a file that was not committed is removed, so a failed write never leaves a partial
// output. check_outputs is the rule that outputs never overwrite without being asked to.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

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

// Throws c2c::Error(kExists) when one of `outs` (empty paths are not asked for) exists and force
// is false, or is one of the inputs (whatever force says); kUsage when two of them name one file;
// kIo when a folder is missing. `force_name` is how the caller asks for overwriting, as the
// message tells it.
void check_outputs(const std::vector<std::filesystem::path>& outs,
                   const std::vector<std::filesystem::path>& inputs, bool force,
                   std::string_view force_name = "--force");

// Writes `text` to `path` through an AtomicFile (no partial file on failure).
void write_text(const std::filesystem::path& path, const std::string& text);

}  // namespace c2c::io
