#include "c2c/pipeline/outputs.h"

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "c2c/brep/shape.h"
#include "c2c/brep/tessellation.h"
#include "c2c/core/error.h"
#include "c2c/core/palette.h"
#include "c2c/core/stopwatch.h"
#include "c2c/export/write_shape.h"
#include "c2c/io/atomic_file.h"
#include "c2c/io/labels_file.h"
#include "c2c/io/write_ply.h"
#include "c2c/report/scan_hints.h"

namespace c2c {

namespace {

// "F<id> <kind>", "(inferred)" added for a face no point supports: what a CAD program lists.
std::vector<std::string> model_face_names(const ConvertResult& r,
                                          const report::ConversionReport& rep) {
  std::vector<std::string> names;
  for (int id : r.model_face_ids) {
    const bool known = id >= 0 && id < static_cast<int>(rep.faces.size()) && rep.faces[id].surface;
    std::string name("F");
    name += std::to_string(id);
    name += ' ';
    name += known ? kind_name(kind_of(*rep.faces[id].surface)) : std::string("unknown");
    if (known && rep.faces[id].inferred) name += " (inferred)";
    names.push_back(std::move(name));
  }
  return names;
}

void write_segments_ply(const std::filesystem::path& path, const PointCloud& cloud,
                        const ConvertResult& r) {
  PointCloud s;
  s.positions = cloud.positions;
  s.normals = r.normals;
  s.grid = cloud.grid;
  s.colors.reserve(cloud.size());
  auto& face = s.attributes["face"];
  for (int l : r.segmentation.labels) {
    face.push_back(l);
    s.colors.push_back(to_rgb(face_colour(l)));
  }
  s.attributes["residual"] = r.segmentation.residuals;
  io::write_ply(path, s);
}

// Per input point (per pixel of an organised scan, -2 where it has no return): its object, -1 on
// the support, -2 neither; object 0 everywhere for a scan that is one part.
std::vector<int> object_labels(const PointCloud& cloud, const ConvertResult& r) {
  const std::vector<int> per_point =
      r.scene ? r.scene->object_of : std::vector<int>(cloud.size(), 0);
  if (!cloud.grid) return per_point;
  std::vector<int> out(static_cast<std::size_t>(cloud.grid->width) * cloud.grid->height, -2);
  for (std::size_t i = 0; i < per_point.size(); ++i) out[cloud.grid->pixel[i]] = per_point[i];
  return out;
}

// The parts of a scene's model: object-1, object-2, ... (object id + 1; an object without a face
// to draw has no part), then the support when it is kept.
std::vector<std::string> model_part_names(const ConvertResult& r) {
  std::vector<std::string> names;
  if (!r.scene) return names;
  for (std::size_t o = 0; o < r.objects.size(); ++o) {
    if (r.objects[o].model.is_null()) continue;
    std::string name("object-");
    name += std::to_string(o + 1);
    names.push_back(std::move(name));
  }
  for (int id : r.model_face_ids)
    if (id == r.scene->support) {
      names.emplace_back("support");
      break;
    }
  return names;
}

// Relative volume difference within which the file read back holds the solid that was built (the
// file's decimal coordinates and the reader's repairs move it by far less).
constexpr double kReadBackVolumeTolerance = 1e-3;

}  // namespace

void check_read_back(const std::filesystem::path& model, const std::string& unit,
                     report::SolidReport& solid) {
  if (!solid.closed || cad_format_from_extension(model) == CadFormat::kStl) return;
  std::ostringstream why;
  why << std::setprecision(6) << model.filename().string();
  try {
    const ShapeSummary s = read_cad_summary(model, unit);
    solid.read_back = report::ReadBack{s.solids, s.faces, s.valid, s.volume};
    const bool agrees =
        s.valid && s.solids == solid.solids &&
        std::abs(s.volume - solid.volume) <= kReadBackVolumeTolerance * std::abs(solid.volume);
    if (agrees || !solid.valid) return;
    why << " read back holds " << s.solids << (s.solids == 1 ? " solid" : " solids") << " ("
        << solid.solids << " built), " << (s.valid ? "valid" : "not valid") << ", volume "
        << s.volume << " (built " << solid.volume << ")";
  } catch (const Error& e) {  // the file is written; what it holds is unknown, not the end
    why << " could not be read back: " << e.what();
  }
  solid.valid = false;
  solid.note = solid.note.empty() ? why.str() : solid.note + "; " + why.str();
}

report::ConversionReport write_conversion(const PointCloud& cloud, const ConvertResult& r,
                                          const io::LengthUnit& unit,
                                          const std::filesystem::path& scan,
                                          const ConversionFiles& files,
                                          const ProgressFn& progress) {
  report::ConversionReport rep = conversion_report(r);
  if (!files.model.empty()) {
    Stopwatch clock;
    WriteShapeOptions options;
    options.unit = unit.name;
    options.face_names = model_face_names(r, rep);
    options.part_names = model_part_names(r);
    write_shape(files.model, r.model, options, progress);
    check_read_back(files.model, unit.name, rep.solid);
    rep.timings.emplace_back("export", clock.lap());
  }
  const Segmentation& seg = r.segmentation;
  if (!files.labels.empty()) io::write_labels(files.labels, seg.labels);
  if (!files.object_labels.empty()) io::write_labels(files.object_labels, object_labels(cloud, r));
  if (!files.segments_ply.empty()) write_segments_ply(files.segments_ply, cloud, r);
  // Absolute paths, so that the report finds its files from anywhere ("-", standard input, stays).
  auto absolute = [](const std::filesystem::path& p) {
    return p.empty() || p == "-" ? p.string() : std::filesystem::absolute(p).string();
  };
  rep.files = {absolute(scan), absolute(files.model), absolute(files.labels), unit.name,
               unit.source};
  if (files.report.empty() && files.html.empty()) return rep;
  const ShapeMesh mesh = tessellate(r.model);
  rep.rescan =
      report::scan_hints(cloud.positions, seg.labels, seg.residuals, rep, mesh, r.model_face_ids);
  const nlohmann::json json = report::report_json(rep);
  if (!files.report.empty()) io::write_text(files.report, json.dump(2) + "\n");
  if (!files.html.empty()) {
    std::string title = scan.filename().string();
    if (title.empty()) title = "points";
    const report::HtmlScene scene{
        title,         unit.name, cloud.positions,  seg.labels,
        seg.residuals, &mesh,     r.model_face_ids, cloud.scanner_position()};
    io::write_text(files.html, report::html_report(json, scene, {files.html_points}));
  }
  return rep;
}

}  // namespace c2c
