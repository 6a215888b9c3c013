#include "c2c/core/error.h"

#include <cstdio>
#include <cstdlib>

#include "c2c/core/assert.h"

namespace c2c {

void throw_format_error(const std::filesystem::path& file, std::int64_t line,
                        const std::string& problem) {
  std::string msg = file.string() + ": ";
  if (line > 0) msg += "line " + std::to_string(line) + ": ";
  throw Error(ErrorCode::kFormat, msg + problem);
}

namespace detail {
void assert_fail(const char* expr, const char* file, int line) {
  std::fprintf(stderr, "cloud2cad: internal check failed: %s (%s:%d)\n", expr, file, line);
  std::abort();
}
}  // namespace detail

}  // namespace c2c
