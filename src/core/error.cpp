#include "c2c/core/error.h"

namespace c2c {

void throw_format_error(const std::filesystem::path& file, std::int64_t line,
                        const std::string& problem) {
  std::string msg = file.string() + ": ";
  if (line > 0) msg += "line " + std::to_string(line) + ": ";
  throw Error(ErrorCode::kFormat, msg + problem);
}

}  // namespace c2c
