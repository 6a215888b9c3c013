// Reading a JSON document that a user may have edited or damaged (report.json, SCAN.gt.json, a
// model index): each value is checked where it is read, and a wrong one is c2c::Error(kFormat)
// naming the file and the field ("R.json: faces[3].rms: is not a number"), never a crash or a
// library exception without a place.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

namespace c2c {

class JsonField {
 public:
  // `where`: the file, for the document itself.
  JsonField(const nlohmann::json& value, std::string where) : j_(value), where_(std::move(where)) {}

  const nlohmann::json& json() const { return j_; }
  const std::string& where() const { return where_; }
  [[noreturn]] void fail(const std::string& why) const;

  bool has(const std::string& key) const { return j_.is_object() && j_.contains(key); }
  JsonField at(const std::string& key) const;  // fails when this is no object or has no `key`
  JsonField at(std::size_t i) const;           // fails when this is no array or too short
  std::size_t size() const;                    // of an array; fails for anything else
  void expect_object() const;

  double number(double lo = -std::numeric_limits<double>::infinity(),
                double hi = std::numeric_limits<double>::infinity()) const;  // finite, in [lo, hi]
  std::int64_t integer(std::int64_t lo, std::int64_t hi) const;              // in [lo, hi]
  std::string text() const;
  bool boolean() const;
  Eigen::Vector3d vector() const;  // [x, y, z], finite

 private:
  const nlohmann::json& j_;
  std::string where_;
};

// A JSON file parsed: c2c::Error kFileNotFound, kIo, or kFormat naming the file when it is not
// JSON.
nlohmann::json read_json_file(const std::filesystem::path& path);

// Counts a double holds exactly: the largest count a reader accepts.
inline constexpr std::int64_t kJsonCountMax = std::int64_t{1} << 53;

}  // namespace c2c
