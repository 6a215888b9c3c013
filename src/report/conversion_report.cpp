#include "c2c/report/conversion_report.h"

#include "c2c/core/error.h"
#include "c2c/core/json_field.h"
#include "c2c/fit/surface_json.h"

namespace c2c::report {

nlohmann::json report_json(const ConversionReport& r) {
  nlohmann::json faces = nlohmann::json::array();
  for (std::size_t i = 0; i < r.faces.size(); ++i) {
    const ReportFace& f = r.faces[i];
    nlohmann::json face = {
        {"id", i},
        {"type", f.surface ? kind_name(kind_of(*f.surface)) : "unknown"},
        {"params", f.surface ? surface_params_json(*f.surface) : nlohmann::json::object()},
        {"points", f.points},
        {"rms", f.rms},
        {"max_error", f.max_error},
        {"area", f.area},
        {"inferred", f.inferred}};
    if (!f.kind_rule.empty()) face["kind_rule"] = f.kind_rule;
    faces.push_back(std::move(face));
  }
  nlohmann::json timings = nlohmann::json::object();
  double total = 0;
  for (const auto& [stage, s] : r.timings) {
    timings[stage] = s;
    total += s;
  }
  timings["total"] = total;
  nlohmann::json solid = {{"closed", r.solid.closed},
                          {"valid", r.solid.valid},
                          {"solids", r.solid.solids},
                          {"volume", r.solid.volume},
                          {"area", r.solid.area},
                          {"centroid", vector_json(r.solid.centroid)},
                          {"principal_moments", vector_json(r.solid.principal_moments)}};
  if (!r.solid.repair.empty()) solid["repair"] = r.solid.repair;
  if (!r.solid.note.empty()) solid["note"] = r.solid.note;
  if (r.solid.dropped_bodies > 0) solid["dropped_bodies"] = r.solid.dropped_bodies;
  if (const auto& b = r.solid.read_back)
    solid["read_back"] = {
        {"solids", b->solids}, {"faces", b->faces}, {"valid", b->valid}, {"volume", b->volume}};
  nlohmann::json relations = nlohmann::json::array();
  for (const ReportRelation& x : r.relations)
    relations.push_back({{"kind", x.kind}, {"faces", {x.a, x.b}}, {"rms_change", x.rms_change}});
  nlohmann::json edges = nlohmann::json::array();
  for (const ReportEdge& e : r.edges)
    edges.push_back({{"faces", {e.a, e.b}}, {"kind", e.kind}, {"length", e.length}});
  nlohmann::json rescan = nlohmann::json::array();
  for (const ScanHint& h : r.rescan)
    rescan.push_back({{"kind", h.kind},
                      {"face", h.face},
                      {"center", vector_json(h.center)},
                      {"radius", h.radius},
                      {"points", h.points},
                      {"note", h.note}});
  const nlohmann::json files = {{"scan", r.files.scan},
                                {"model", r.files.model},
                                {"labels", r.files.labels},
                                {"unit", r.files.unit},
                                {"unit_source", r.files.unit_source}};
  nlohmann::json out = {{"points", r.points}, {"spacing", r.spacing},        {"noise", r.noise},
                        {"faces", faces},     {"relations", relations},      {"edges", edges},
                        {"solid", solid},     {"timings", timings},          {"rescan", rescan},
                        {"files", files},     {"model_faces", r.model_faces}};
  if (!r.noise_rule.empty()) out["noise_rule"] = r.noise_rule;  // written only when known
  if (r.support)
    out["support"] = {{"face", r.support->face},
                      {"plane", surface_params_json(Surface(r.support->plane))}};
  if (r.support || !r.objects.empty()) {
    nlohmann::json objects = nlohmann::json::array();
    for (std::size_t i = 0; i < r.objects.size(); ++i) {
      const ObjectReport& o = r.objects[i];
      nlohmann::json os = {{"closed", o.closed},
                           {"valid", o.valid},
                           {"volume", o.volume},
                           {"area", o.area},
                           {"inferred_faces", o.inferred_faces}};
      if (!o.note.empty()) os["note"] = o.note;
      if (o.dropped_bodies > 0) os["dropped_bodies"] = o.dropped_bodies;
      objects.push_back(
          {{"id", i},
           {"faces", o.faces},
           {"points", o.points},
           {"bbox", {{"min", vector_json(o.bbox_min)}, {"max", vector_json(o.bbox_max)}}},
           {"solid", os}});
    }
    out["objects"] = std::move(objects);
  }
  return out;
}

namespace {

// A face id of a report with `faces` faces; -1 (none, the scan boundary) where allowed.
int face_id(const JsonField& f, std::size_t faces, bool none_allowed) {
  return static_cast<int>(f.integer(none_allowed ? -1 : 0, static_cast<std::int64_t>(faces) - 1));
}

std::pair<int, int> face_pair(const JsonField& f, std::size_t faces) {
  if (f.size() != 2) f.fail("is not [face, face]");
  return {face_id(f.at(std::size_t{0}), faces, true), face_id(f.at(1), faces, true)};
}

std::size_t count(const JsonField& f) {
  return static_cast<std::size_t>(f.integer(0, kJsonCountMax));
}

// objects[i] of a report with `faces` faces.
ObjectReport object_from_json(const JsonField& o, std::size_t i, std::size_t faces) {
  if (o.has("id") && o.at("id").integer(0, kJsonCountMax) != static_cast<std::int64_t>(i))
    o.at("id").fail("is not the object's place in the list (" + std::to_string(i) + ")");
  auto ids = [faces](const JsonField& l) {
    std::vector<int> out;
    for (std::size_t k = 0; k < l.size(); ++k) out.push_back(face_id(l.at(k), faces, false));
    return out;
  };
  ObjectReport object;
  object.faces = ids(o.at("faces"));
  if (o.has("points")) object.points = count(o.at("points"));
  if (o.has("bbox")) {
    object.bbox_min = o.at("bbox").at("min").vector();
    object.bbox_max = o.at("bbox").at("max").vector();
  }
  if (o.has("solid")) {
    const JsonField s = o.at("solid");
    object.closed = s.at("closed").boolean();
    object.valid = s.at("valid").boolean();
    if (s.has("volume")) object.volume = s.at("volume").number();
    if (s.has("area")) object.area = s.at("area").number(0);
    if (s.has("inferred_faces")) object.inferred_faces = ids(s.at("inferred_faces"));
    if (s.has("note")) object.note = s.at("note").text();
    if (s.has("dropped_bodies"))
      object.dropped_bodies = static_cast<int>(count(s.at("dropped_bodies")));
  }
  return object;
}

}  // namespace

ConversionReport report_from_json(const nlohmann::json& doc, const std::string& where) {
  const JsonField root(doc, where);
  if (!doc.is_object() || !root.has("faces")) root.fail("is not a cloud2cad report (no \"faces\")");
  ConversionReport r;
  if (root.has("points")) r.points = count(root.at("points"));
  if (root.has("spacing")) r.spacing = root.at("spacing").number(0);
  if (root.has("noise")) r.noise = root.at("noise").number(0);
  if (root.has("noise_rule")) r.noise_rule = root.at("noise_rule").text();
  const JsonField faces = root.at("faces");
  const std::size_t n = faces.size();
  for (std::size_t i = 0; i < n; ++i) {
    const JsonField f = faces.at(i);
    if (f.has("id") && f.at("id").integer(0, kJsonCountMax) != static_cast<std::int64_t>(i))
      f.at("id").fail("is not the face's place in the list (" + std::to_string(i) + ")");
    ReportFace face;
    face.surface = surface_from_json(f.json(), f.where());
    if (f.has("points")) face.points = count(f.at("points"));
    if (f.has("rms")) face.rms = f.at("rms").number(0);
    if (f.has("max_error")) face.max_error = f.at("max_error").number(0);
    if (f.has("area")) face.area = f.at("area").number(0);
    if (f.has("inferred")) face.inferred = f.at("inferred").boolean();
    if (f.has("kind_rule")) face.kind_rule = f.at("kind_rule").text();
    r.faces.push_back(std::move(face));
  }
  if (root.has("relations")) {
    const JsonField list = root.at("relations");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const JsonField x = list.at(i);
      const auto [a, b] = face_pair(x.at("faces"), n);
      r.relations.push_back(
          {x.at("kind").text(), a, b, x.has("rms_change") ? x.at("rms_change").number() : 0.0});
    }
  }
  if (root.has("edges")) {
    const JsonField list = root.at("edges");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const JsonField e = list.at(i);
      const auto [a, b] = face_pair(e.at("faces"), n);
      r.edges.push_back(
          {a, b, e.at("kind").text(), e.has("length") ? e.at("length").number(0) : 0.0});
    }
  }
  if (root.has("solid")) {
    const JsonField s = root.at("solid");
    r.solid.closed = s.at("closed").boolean();
    r.solid.valid = s.at("valid").boolean();
    if (s.has("volume")) r.solid.volume = s.at("volume").number();
    if (s.has("area")) r.solid.area = s.at("area").number(0);
    if (s.has("centroid")) r.solid.centroid = s.at("centroid").vector();
    if (s.has("principal_moments")) r.solid.principal_moments = s.at("principal_moments").vector();
    if (s.has("repair")) r.solid.repair = s.at("repair").text();
    if (s.has("note")) r.solid.note = s.at("note").text();
    if (s.has("solids")) r.solid.solids = static_cast<int>(count(s.at("solids")));
    if (s.has("dropped_bodies"))
      r.solid.dropped_bodies = static_cast<int>(count(s.at("dropped_bodies")));
    if (s.has("read_back")) {
      const JsonField b = s.at("read_back");
      r.solid.read_back =
          ReadBack{static_cast<int>(count(b.at("solids"))), static_cast<int>(count(b.at("faces"))),
                   b.at("valid").boolean(), b.at("volume").number(0)};
    }
  }
  if (root.has("timings")) {
    const JsonField t = root.at("timings");
    t.expect_object();
    for (const auto& item : t.json().items())
      if (item.key() != "total") r.timings.emplace_back(item.key(), t.at(item.key()).number(0));
  }
  if (root.has("rescan")) {
    const JsonField list = root.at("rescan");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const JsonField h = list.at(i);
      r.rescan.push_back({h.at("kind").text(), face_id(h.at("face"), n, true),
                          h.at("center").vector(), h.at("radius").number(0), count(h.at("points")),
                          h.has("note") ? h.at("note").text() : std::string()});
    }
  }
  if (root.has("files")) {
    const JsonField files = root.at("files");
    files.expect_object();
    auto path = [&files](const char* key) {
      return files.has(key) ? files.at(key).text() : std::string();
    };
    r.files = {path("scan"), path("model"), path("labels"),
               files.has("unit") ? files.at("unit").text() : "MM",
               files.has("unit_source") ? files.at("unit_source").text() : std::string()};
  }
  if (root.has("model_faces")) {
    const JsonField list = root.at("model_faces");
    for (std::size_t i = 0; i < list.size(); ++i)
      r.model_faces.push_back(face_id(list.at(i), n, true));
  }
  if (root.has("support")) {
    const JsonField support = root.at("support");
    const JsonField plane = support.at("plane");
    const Eigen::Vector3d normal = plane.at("normal").vector();
    if (!(normal.norm() > 0)) plane.at("normal").fail("is not a direction");
    r.support = SupportReport{face_id(support.at("face"), n, false),
                              Plane{plane.at("point").vector(), normal.normalized()}};
  }
  if (root.has("objects"))
    for (std::size_t i = 0, count = root.at("objects").size(); i < count; ++i)
      r.objects.push_back(object_from_json(root.at("objects").at(i), i, n));
  return r;
}

ConversionReport read_report(const std::filesystem::path& path) {
  return report_from_json(read_json_file(path), path.string());
}

}  // namespace c2c::report
