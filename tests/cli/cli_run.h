// Runs the cloud2cad binary in tests: exit code, stdout, stderr.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include "test_util.h"

namespace c2c {

struct CliRun {
  int code;
  std::string out;
  std::string err;
};

inline CliRun run(const std::string& args, const test::TempDir& dir) {
  const auto err_file = dir / "stderr.txt";
  const std::string cmd = std::string(C2C_CLI) + " " + args + " 2>" + err_file.string();
  CliRun r{};
  FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_file);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  std::filesystem::remove(err_file);
  return r;
}

// Runs a shell command and returns what it printed (stdout and stderr).
inline std::string shell_output(const std::string& command) {
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  std::string out;
  if (!p) return out;
  std::array<char, 4096> buf;
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  ::pclose(p);
  return out;
}

}  // namespace c2c
