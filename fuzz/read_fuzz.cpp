// A libFuzzer target: one scan reader (C2C_FUZZ_PARSE and the file name C2C_FUZZ_FILE, set per
// target) on arbitrary bytes, with and without --skip-bad-lines (the last byte's low bit). A
// c2c::Error naming a malformed or unusable input is a right answer; a crash, a sanitizer report,
// a hang, an allocation past the limit or an internal error (an inconsistent cloud) is a finding.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "c2c/core/error.h"
#include "c2c/io/formats.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  c2c::io::ReadOptions options;
  options.skip_bad_lines = size > 0 && (data[size - 1] & 1);
  c2c::io::ReadReport report;
  try {
    const c2c::PointCloud cloud = c2c::io::C2C_FUZZ_PARSE(C2C_FUZZ_FILE, bytes, options, report);
    cloud.check_consistent();
  } catch (const c2c::Error& e) {
    if (e.code() == c2c::ErrorCode::kInternal) std::abort();
  }
  return 0;
}
