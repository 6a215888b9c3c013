// The ground truth of a synthetic scan as two files beside it (`cloud2cad synth` writes them,
// `cloud2cad eval` and the benches read them): SCAN.gt.txt, "face group" per point (-1 -1 for an
// outlier, io/labels_file.h), and SCAN.gt.json, the settings of the scan and every face's id,
// group, area, kind and parameters ("bspline" for a face no analytic surface describes), with the
// model's volume, area and bounding-box diagonal, and `support`, the id of the table's face, when
// the model stands on one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "c2c/synth/sample_model.h"

namespace c2c::synth {

// What made the scan, recorded in SCAN.gt.json.
struct TruthSettings {
  std::string model;
  double noise = 0;
  double outliers = 0;
  std::uint64_t seed = 0;
  std::string sensor = "ideal";  // the scanner's error model: "ideal" or "depth-camera"
};

// Both files through AtomicFile (no partial file on failure).
void write_truth(const GroundTruth& truth, const TruthSettings& settings,
                 const std::filesystem::path& txt, const std::filesystem::path& json);

// SCAN.gt.json read back into `faces`, volume, area and diagonal (face and group stay empty):
// c2c::Error(kFormat) naming `where` and the field for anything malformed (ids that repeat,
// negative groups, a diagonal that is not positive, bad parameters).
GroundTruth truth_from_json(const nlohmann::json& doc, const std::string& where);

// Both files: per point face and group from `txt`, each group one of the json's (or -1).
GroundTruth read_truth(const std::filesystem::path& txt, const std::filesystem::path& json);

}  // namespace c2c::synth
