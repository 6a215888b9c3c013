// A libFuzzer target: one of the JSON loaders (C2C_FUZZ_JSON, set per target: report, truth or
// index) on arbitrary bytes. A c2c::Error naming a malformed input is a right answer; a crash, a
// sanitizer report, a hang or an internal error is a finding, and so is a loaded document that
// its user then trips over: a report that does not read back once written again, an index that
// search cannot run on.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "c2c/core/error.h"
#if C2C_FUZZ_JSON == 1
#include "c2c/report/conversion_report.h"
#elif C2C_FUZZ_JSON == 2
#include "c2c/synth/truth_files.h"
#else
#include "c2c/retrieve/model_index.h"
#include "c2c/retrieve/search.h"
#endif

namespace {

[[noreturn]] void finding(const char* what) {
  std::fputs(what, stderr);
  std::abort();
}

void load(const nlohmann::json& doc) {
#if C2C_FUZZ_JSON == 1
  const c2c::report::ConversionReport r = c2c::report::report_from_json(doc, "fuzz.json");
  try {
    c2c::report::report_from_json(c2c::report::report_json(r), "written again");
  } catch (const c2c::Error& e) {
    finding(e.what());
  }
#elif C2C_FUZZ_JSON == 2
  c2c::synth::truth_from_json(doc, "fuzz.gt.json");
#else
  const c2c::retrieve::ModelIndex index = c2c::retrieve::index_from_json(doc, "fuzz.json");
  // A query of two faces, a plane and a cylinder about z (unit radius), 200 points each.
  static const c2c::retrieve::Query query = [] {
    std::vector<Eigen::Vector3d> p, n;
    std::vector<int> labels;
    for (int i = 0; i < 200; ++i) {
      const double u = (i % 20) / 10.0, v = (i / 20) / 5.0, a = 0.0314 * i;
      p.emplace_back(u - 1, v - 1, 0);
      n.emplace_back(0, 0, 1);
      labels.push_back(0);
      p.emplace_back(std::cos(a), std::sin(a), 0.2 + v);
      n.emplace_back(std::cos(a), std::sin(a), 0);
      labels.push_back(1);
    }
    const std::vector<std::optional<c2c::Surface> > faces = {
        c2c::Plane{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()},
        c2c::Cylinder{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1.0}};
    return c2c::retrieve::make_query(p, n, labels, faces, 0.05, 0.001, std::nullopt);
  }();
  c2c::retrieve::search(index, query, {});
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const nlohmann::json doc = nlohmann::json::parse(data, data + size, nullptr, false);
  if (doc.is_discarded()) return 0;  // not JSON: the loaders' callers say so before they run
  try {
    load(doc);
  } catch (const c2c::Error& e) {
    if (e.code() == c2c::ErrorCode::kInternal) finding(e.what());
  }
  return 0;
}
