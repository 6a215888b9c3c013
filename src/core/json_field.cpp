#include "c2c/core/json_field.h"

#include <cmath>
#include <fstream>

#include "c2c/core/error.h"

namespace c2c {

nlohmann::json read_json_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw Error(ErrorCode::kFileNotFound, path.string() + ": no such file");
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, path.string() + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorCode::kFormat, path.string() + ": not valid JSON: " + e.what());
  }
}

void JsonField::fail(const std::string& why) const {
  throw Error(ErrorCode::kFormat, where_ + ": " + why);
}

JsonField JsonField::at(const std::string& key) const {
  expect_object();
  const auto it = j_.find(key);
  if (it == j_.end()) fail("has no \"" + key + "\"");
  return {*it, where_ + "." + key};
}

JsonField JsonField::at(std::size_t i) const {
  if (i >= size()) fail("has no element " + std::to_string(i));
  return {j_[i], where_ + "[" + std::to_string(i) + "]"};
}

std::size_t JsonField::size() const {
  if (!j_.is_array()) fail("is not an array");
  return j_.size();
}

void JsonField::expect_object() const {
  if (!j_.is_object()) fail("is not an object");
}

double JsonField::number(double lo, double hi) const {
  if (!j_.is_number()) fail("is not a number");
  const double x = j_.get<double>();
  if (!std::isfinite(x)) fail("is not finite");
  if (x < lo || x > hi)
    fail(std::to_string(x) + " is not in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

std::int64_t JsonField::integer(std::int64_t lo, std::int64_t hi) const {
  if (!j_.is_number_integer()) fail("is not an integer");
  if (j_.is_number_unsigned() && j_.get<std::uint64_t>() > static_cast<std::uint64_t>(hi))
    fail(std::to_string(j_.get<std::uint64_t>()) + " is over " + std::to_string(hi));
  const std::int64_t x = j_.get<std::int64_t>();
  if (x < lo || x > hi)
    fail(std::to_string(x) + " is not in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

std::string JsonField::text() const {
  if (!j_.is_string()) fail("is not a string");
  return j_.get<std::string>();
}

bool JsonField::boolean() const {
  if (!j_.is_boolean()) fail("is not true or false");
  return j_.get<bool>();
}

Eigen::Vector3d JsonField::vector() const {
  if (!j_.is_array() || j_.size() != 3) fail("is not [x, y, z]");
  return {at(std::size_t{0}).number(), at(1).number(), at(2).number()};
}

}  // namespace c2c
