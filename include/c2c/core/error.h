// c2c::Error: the one exception type for input, I/O and environment failures.
// Its message names the file, the place in it (line, element, byte offset) and the problem.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace c2c {

enum class ErrorCode : std::uint8_t {
  kFileNotFound = 1,  // missing input
  kIo,                // read/write failure of an existing path
  kFormat,            // malformed or unsupported content
  kInput,             // well-formed content that the algorithm cannot use (too few points, ...)
  kUsage,             // bad command-line or option values
  kExists,            // output would overwrite something the user gave us
  kInternal,          // a library failed where it should not
};

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, std::string message)
      : std::runtime_error(std::move(message)), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

// "FILE: line N: PROBLEM" / "FILE: PROBLEM" (line <= 0 means no line).
[[noreturn]] void throw_format_error(const std::filesystem::path& file, std::int64_t line,
                                     const std::string& problem);

}  // namespace c2c
