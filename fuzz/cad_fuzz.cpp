// A libFuzzer target: read_cad, as `cloud2cad index` and `search` read a library's models, on
// arbitrary bytes saved as a file of the extension C2C_FUZZ_EXT (.step or .iges). A c2c::Error
// naming an unreadable file is a right answer; a crash, a sanitizer report, a hang or an internal
// error is a finding (OpenCASCADE's own readers are not instrumented: their memory errors show
// only when they crash).
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "c2c/brep/shape.h"
#include "c2c/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                            ("c2c-fuzz-" + std::to_string(getpid()) + C2C_FUZZ_EXT);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const c2c::Shape shape = c2c::read_cad(file);
    (void)shape.summary();
  } catch (const c2c::Error& e) {
    if (e.code() == c2c::ErrorCode::kInternal) std::abort();
  }
  return 0;
}
