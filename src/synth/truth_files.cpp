#include "c2c/synth/truth_files.h"

#include <set>

#include "c2c/core/error.h"
#include "c2c/core/json_field.h"
#include "c2c/fit/surface_json.h"
#include "c2c/io/atomic_file.h"
#include "c2c/io/labels_file.h"

namespace c2c::synth {

void write_truth(const GroundTruth& truth, const TruthSettings& settings,
                 const std::filesystem::path& txt, const std::filesystem::path& json) {
  nlohmann::json faces = nlohmann::json::array();
  for (const FaceInfo& f : truth.faces) {
    nlohmann::json j = {{"id", f.id}, {"group", f.group}, {"area", f.area}};
    j["type"] = f.surface ? kind_name(kind_of(*f.surface)) : "bspline";
    if (f.surface) j["params"] = surface_params_json(*f.surface);
    faces.push_back(j);
  }
  nlohmann::json doc = {
      {"model", settings.model},       {"points", truth.face.size()}, {"noise", settings.noise},
      {"outliers", settings.outliers}, {"seed", settings.seed},       {"diagonal", truth.diagonal},
      {"volume", truth.volume},        {"area", truth.area},          {"faces", faces}};
  doc["sensor"] = settings.sensor;
  if (truth.support >= 0) doc["support"] = truth.support;
  io::AtomicFile labels(txt);
  for (std::size_t i = 0; i < truth.face.size(); ++i)
    labels.stream() << truth.face[i] << ' ' << truth.group[i] << '\n';
  labels.commit();
  io::AtomicFile out(json);
  out.stream() << doc.dump(2) << '\n';
  out.commit();
}

GroundTruth truth_from_json(const nlohmann::json& doc, const std::string& where) {
  const JsonField root(doc, where);
  root.expect_object();
  GroundTruth t;
  t.diagonal = root.at("diagonal").number(0);
  if (!(t.diagonal > 0)) root.at("diagonal").fail("is not positive");
  if (root.has("volume")) t.volume = root.at("volume").number();
  if (root.has("area")) t.area = root.at("area").number(0);
  const JsonField faces = root.at("faces");
  std::set<int> ids;
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const JsonField f = faces.at(i);
    FaceInfo face;
    face.id = static_cast<int>(f.at("id").integer(0, std::numeric_limits<int>::max()));
    if (!ids.insert(face.id).second) f.at("id").fail("repeats an earlier face's id");
    face.group = static_cast<int>(f.at("group").integer(0, std::numeric_limits<int>::max()));
    if (f.has("area")) face.area = f.at("area").number(0);
    face.surface = surface_from_json(f.json(), f.where());
    t.faces.push_back(face);
  }
  if (root.has("support")) {
    t.support = static_cast<int>(root.at("support").integer(0, std::numeric_limits<int>::max()));
    if (!ids.count(t.support)) root.at("support").fail("is not a face's id");
  }
  return t;
}

GroundTruth read_truth(const std::filesystem::path& txt, const std::filesystem::path& json) {
  GroundTruth t = truth_from_json(read_json_file(json), json.string());
  t.face = io::read_labels(txt, 0);
  t.group = io::read_labels(txt, 1);
  std::set<int> ids, groups;
  for (const FaceInfo& f : t.faces) {
    ids.insert(f.id);
    groups.insert(f.group);
  }
  for (std::size_t i = 0; i < t.face.size(); ++i) {
    const bool outlier = t.face[i] == -1 && t.group[i] == -1;
    if (!outlier && (!ids.count(t.face[i]) || !groups.count(t.group[i])))
      throw Error(ErrorCode::kFormat, txt.string() + ": point " + std::to_string(i) + " has face " +
                                          std::to_string(t.face[i]) + " and group " +
                                          std::to_string(t.group[i]) + ", which " +
                                          json.filename().string() + " does not have");
  }
  return t;
}

}  // namespace c2c::synth
