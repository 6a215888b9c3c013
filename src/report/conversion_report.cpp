#include "c2c/report/conversion_report.h"

#include "c2c/report/surface_json.h"

namespace c2c::report {

nlohmann::json report_json(const ConversionReport& r) {
  nlohmann::json faces = nlohmann::json::array();
  for (std::size_t i = 0; i < r.faces.size(); ++i) {
    const ReportFace& f = r.faces[i];
    faces.push_back({{"id", i},
                     {"type", f.surface ? kind_name(kind_of(*f.surface)) : "unknown"},
                     {"params", f.surface ? surface_params_json(*f.surface) : nlohmann::json::object()},
                     {"points", f.points},
                     {"rms", f.rms},
                     {"max_error", f.max_error},
                     {"area", f.area},
                     {"inferred", f.inferred}});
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
                          {"volume", r.solid.volume},
                          {"area", r.solid.area},
                          {"centroid", vector_json(r.solid.centroid)},
                          {"principal_moments", vector_json(r.solid.principal_moments)}};
  if (!r.solid.repair.empty()) solid["repair"] = r.solid.repair;
  if (!r.solid.note.empty()) solid["note"] = r.solid.note;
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
                                {"unit", r.files.unit}};
  return {{"points", r.points},
          {"spacing", r.spacing},
          {"noise", r.noise},
          {"faces", faces},
          {"relations", relations},
          {"edges", edges},
          {"solid", solid},
          {"timings", timings},
          {"rescan", rescan},
          {"files", files},
          {"model_faces", r.model_faces}};
}

}  // namespace c2c::report
