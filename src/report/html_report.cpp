#include "c2c/report/html_report.h"

#include <algorithm>
#include <cstring>
#include <map>

#include "c2c/core/base64.h"
#include "c2c/core/error.h"
#include "c2c/core/palette.h"
#include "report_template.h"

namespace c2c::report {

namespace {

void push(std::vector<float>& out, const Eigen::Vector3d& p, const Eigen::Vector3d& origin) {
  const Eigen::Vector3d q = p - origin;
  out.insert(out.end(),
             {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())});
}

// JSON that may sit inside a <script> element: no "</" (so no "</script>") and ASCII only.
std::string script_json(const nlohmann::json& j) {
  const std::string s = j.dump(-1, ' ', /*ensure_ascii=*/true);
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<' && i + 1 < s.size() && (s[i + 1] == '/' || s[i + 1] == '!'))
      out += "\\u003c";
    else
      out += s[i];
  }
  return out;
}

using FacePair = std::pair<int, int>;
FacePair ordered(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

// The palette (core/palette.h) for the viewer: by kind, by face id for every face, unassigned.
nlohmann::json palette_json(std::size_t faces) {
  nlohmann::json kinds = nlohmann::json::object();
  for (const char* k : {"plane", "cylinder", "sphere", "cone", "torus", "bspline", "unknown"})
    kinds[k] = kind_colour(k);
  nlohmann::json by_face = nlohmann::json::array();
  for (std::size_t f = 0; f < faces; ++f) by_face.push_back(face_colour(static_cast<int>(f)));
  return {{"kinds", kinds}, {"faces", by_face}, {"unassigned", unassigned_colour()}};
}

}  // namespace

std::string html_report(const nlohmann::json& report, const HtmlScene& sc, const HtmlOptions& opt) {
  const std::size_t n = sc.positions.size();
  if (sc.labels.size() != n || sc.residuals.size() != n)
    throw Error(ErrorCode::kInternal,
                "html_report: labels and residuals must have one entry per point");
  const ShapeMesh empty;
  const ShapeMesh& mesh = sc.mesh ? *sc.mesh : empty;
  auto report_face = [&](int mesh_face) {
    return mesh_face >= 0 && mesh_face < static_cast<int>(sc.model_faces.size())
               ? sc.model_faces[mesh_face]
               : -1;
  };

  // Coordinates relative to the middle of the data: float32 keeps them exact enough to draw.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& p : sc.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  for (const auto& p : mesh.vertices) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3d origin =
      lo.x() <= hi.x() ? Eigen::Vector3d(0.5 * (lo + hi)) : Eigen::Vector3d::Zero();

  const std::size_t shown = std::min(n, opt.max_points);
  std::vector<float> positions, residuals;
  std::vector<std::int32_t> labels;
  positions.reserve(3 * shown);
  for (std::size_t k = 0; k < shown; ++k) {
    const std::size_t i = k * n / shown;  // an even subsample, in input order
    push(positions, sc.positions[i], origin);
    labels.push_back(sc.labels[i]);
    residuals.push_back(static_cast<float>(sc.residuals[i]));
  }

  std::vector<float> mesh_positions, mesh_normals;
  std::vector<std::uint32_t> indices;
  std::vector<std::int32_t> vertex_face(mesh.vertices.size(), -1);
  for (const auto& v : mesh.vertices) push(mesh_positions, v, origin);
  for (const auto& v : mesh.normals) push(mesh_normals, v, Eigen::Vector3d::Zero());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int v : mesh.triangles[t]) {
      indices.push_back(static_cast<std::uint32_t>(v));
      vertex_face[v] = report_face(mesh.triangle_face[t]);
    }

  // Edge kinds by the pair of report faces they separate (report "edges"); a free boundary is
  // approximate, an edge the report does not list between two faces exact.
  std::map<FacePair, std::string> kinds;
  for (const auto& e : report.value("edges", nlohmann::json::array())) {
    const auto& f = e.at("faces");
    kinds[ordered(f.at(0).get<int>(), f.at(1).get<int>())] = e.at("kind").get<std::string>();
  }
  std::map<std::string, std::vector<float>> segments{
      {"exact", {}}, {"tangent", {}}, {"approximate", {}}};
  for (const MeshEdge& e : mesh.edges) {
    const int a = report_face(e.face_a), b = e.face_b >= 0 ? report_face(e.face_b) : -1;
    std::string kind = "exact";
    if (e.face_b < 0)
      kind = "approximate";
    else if (const auto it = kinds.find(ordered(a, b)); it != kinds.end())
      kind = it->second;
    if (!segments.count(kind)) kind = "exact";
    std::vector<float>& out = segments[kind];
    for (std::size_t i = 0; i + 1 < e.points.size(); ++i) {
      push(out, e.points[i], origin);
      push(out, e.points[i + 1], origin);
    }
  }

  nlohmann::json edges = nlohmann::json::object();
  for (const auto& [kind, v] : segments) edges[kind] = base64_of(v);
  const nlohmann::json scene = {
      {"title", sc.title},
      {"unit", sc.unit},
      {"origin", {origin.x(), origin.y(), origin.z()}},
      {"total_points", n},
      {"points",
       {{"positions", base64_of(positions)},
        {"labels", base64_of(labels)},
        {"residuals", base64_of(residuals)}}},
      {"mesh",
       {{"positions", base64_of(mesh_positions)},
        {"normals", base64_of(mesh_normals)},
        {"indices", base64_of(indices)},
        {"vertex_face", base64_of(vertex_face)}}},
      {"edges", edges},
      {"palette", palette_json(report.value("faces", nlohmann::json::array()).size())},
      {"view_from",
       sc.view_from ? nlohmann::json{sc.view_from->x() - origin.x(), sc.view_from->y() - origin.y(),
                                     sc.view_from->z() - origin.z()}
                    : nlohmann::json()}};

  const std::string data = "<script id=\"c2c-report\" type=\"application/json\">" +
                           script_json(report) +
                           "</script>\n<script id=\"c2c-scene\" type=\"application/json\">" +
                           script_json(scene) + "</script>";
  const std::string_view page = detail::report_template();
  const std::string_view marker = "<!--C2C-DATA-->";
  const std::size_t at = page.find(marker);
  if (at == std::string_view::npos)
    throw Error(ErrorCode::kInternal, "the report page template has no data marker");
  std::string out;
  out.reserve(page.size() + data.size());
  out.append(page.substr(0, at)).append(data).append(page.substr(at + marker.size()));
  return out;
}

}  // namespace c2c::report
