// Helpers shared by the tests: a temporary folder that cleans itself up, file writers, the
// shared real-data folder (tests that need it skip themselves when it is absent), seeded samples.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "c2c/core/draws.h"

namespace c2c::test {

class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("c2c-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::filesystem::path write_file(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

inline std::filesystem::path shared_data() { return C2C_SHARED_DATA; }

#define C2C_REQUIRE_SHARED(rel)                                                 \
  const std::filesystem::path shared_file = ::c2c::test::shared_data() / (rel); \
  if (!std::filesystem::exists(shared_file)) GTEST_SKIP() << "shared data absent: " << shared_file;

// Uniform random point on the unit sphere.
inline Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0, 1);
  return draw_vector(g, rng).normalized();
}

template <typename T>
std::string bytes_of(const T& v) {
  return std::string(reinterpret_cast<const char*>(&v), sizeof(T));
}

}  // namespace c2c::test
