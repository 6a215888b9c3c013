#include "c2c/retrieve/model_index.h"

#include <algorithm>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "c2c/brep/face_analysis.h"
#include "c2c/brep/tessellation.h"
#include "c2c/core/base64.h"
#include "c2c/core/error.h"
#include "c2c/core/json_field.h"
#include "c2c/fit/surface_json.h"
#include "c2c/io/atomic_file.h"

namespace c2c::retrieve {

namespace {

constexpr const char* kFormat = "cloud2cad model index";

// Area-uniform samples on the mesh triangles, moved onto the exact surface of their feature.
void sample_surface(IndexedModel& m, const ShapeMesh& mesh, const std::vector<int>& feature_of_face,
                    int count) {
  std::vector<double> cumulative;
  double total = 0;
  for (const auto& t : mesh.triangles) {
    total += 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                       .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                       .norm();
    cumulative.push_back(total);
  }
  if (total <= 0) return;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < count; ++k) {
    const std::size_t t = std::min<std::size_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), u(rng) * total) - cumulative.begin(),
        mesh.triangles.size() - 1);
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d &p0 = mesh.vertices[tri[0]], &p1 = mesh.vertices[tri[1]],
                          &p2 = mesh.vertices[tri[2]];
    Eigen::Vector3d p = p0 + a * (p1 - p0) + b * (p2 - p0);
    Eigen::Vector3d n = (p1 - p0).cross(p2 - p0).normalized();
    const int f = feature_of_face[mesh.triangle_face[t]];
    if (f >= 0) {
      const Surface& s = m.features[f].surface;
      p = project(s, p);
      const Eigen::Vector3d sn = surface_normal(s, p);
      n = sn.dot(n) >= 0 ? sn : Eigen::Vector3d(-sn);
    }
    m.samples.push_back(p.cast<float>());
    m.sample_normals.push_back(n.cast<float>());
    m.sample_feature.push_back(f);
  }
}

// Concentric spheres only (spherical), or all features about one axis: cylinders, cones and tori
// on it, spheres centred on it, planes across it (axisymmetric).
void find_axis(IndexedModel& m) {
  const double tol = 1e-4 * m.diagonal;
  if (!m.features.empty() &&
      std::all_of(m.features.begin(), m.features.end(), [&](const Feature& f) {
        return std::holds_alternative<Sphere>(f.surface) &&
               (std::get<Sphere>(f.surface).center - std::get<Sphere>(m.features[0].surface).center)
                       .norm() < tol;
      })) {
    m.spherical = true;
    m.axis_point = std::get<Sphere>(m.features[0].surface).center;
    return;
  }
  std::optional<Eigen::Vector3d> dir, point;
  for (const Feature& f : m.features)
    if (!std::holds_alternative<Plane>(f.surface) && !std::holds_alternative<Sphere>(f.surface)) {
      dir = direction(f.surface);
      point = std::visit(
          [](const auto& x) -> Eigen::Vector3d {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, Cylinder>)
              return x.axis_point;
            else if constexpr (std::is_same_v<T, Cone>)
              return x.apex;
            else if constexpr (std::is_same_v<T, Torus>)
              return x.center;
            else
              return Eigen::Vector3d::Zero();
          },
          f.surface);
      break;
    }
  if (!dir) return;
  const Cylinder axis{*point, *dir, 0};
  for (const Feature& f : m.features) {
    const auto d = direction(f.surface);
    if (std::holds_alternative<Plane>(f.surface)) {
      if (d->cross(*dir).norm() > 1e-4) return;
    } else if (std::holds_alternative<Sphere>(f.surface)) {
      if (anchor_distance(f.surface, axis) > tol) return;
    } else if (d->cross(*dir).norm() > 1e-4 || anchor_distance(f.surface, axis) > tol) {
      return;
    }
  }
  m.axisymmetric = true;
  m.axis_point = *point;
  m.axis_dir = *dir;
}

nlohmann::json model_json(const IndexedModel& m) {
  nlohmann::json features = nlohmann::json::array();
  for (const Feature& f : m.features) {
    features.push_back({{"type", kind_name(kind_of(f.surface))},
                        {"params", surface_params_json(f.surface)},
                        {"area", f.weight},
                        {"faces", f.faces}});
  }
  nlohmann::json relations = nlohmann::json::array();
  for (const Relation& r : m.relations)
    relations.push_back({r.a, r.b, r.angle_deg, r.distance, r.adjacent});
  std::vector<float> samples;
  for (std::size_t i = 0; i < m.samples.size(); ++i)
    for (const Eigen::Vector3f& v : {m.samples[i], m.sample_normals[i]})
      samples.insert(samples.end(), {v.x(), v.y(), v.z()});
  nlohmann::json j = {{"path", m.path}, {"size", m.file_size}, {"mtime", m.mtime}};
  if (!m.error.empty()) {
    j["error"] = m.error;
    return j;
  }
  j.update({{"cad_faces", m.cad_faces},
            {"diagonal", m.diagonal},
            {"area", m.area},
            {"features", features},
            {"relations", relations},
            {"axisymmetric", m.axisymmetric},
            {"spherical", m.spherical},
            {"axis", {vector_json(m.axis_point), vector_json(m.axis_dir)}},
            {"samples", base64_of(samples)},
            {"sample_features", base64_of(m.sample_feature)}});
  return j;
}

// One model of the index read back; everything search relies on is checked here (feature indices
// of the relations and the sample, finite samples), so that a damaged index is a format error.
IndexedModel model_from_json(const JsonField& j) {
  IndexedModel m;
  m.path = j.at("path").text();
  m.file_size = static_cast<std::uintmax_t>(
      j.at("size").integer(0, std::numeric_limits<std::int64_t>::max()));
  m.mtime = j.at("mtime").integer(std::numeric_limits<std::int64_t>::min(),
                                  std::numeric_limits<std::int64_t>::max());
  if (j.has("error")) {
    m.error = j.at("error").text();
    return m;
  }
  m.cad_faces = static_cast<int>(j.at("cad_faces").integer(0, std::numeric_limits<int>::max()));
  m.diagonal = j.at("diagonal").number(0);
  m.area = j.at("area").number(0);
  const JsonField features = j.at("features");
  for (std::size_t i = 0; i < features.size(); ++i) {
    const JsonField f = features.at(i);
    const auto s = surface_from_json(f.json(), f.where());
    if (!s) f.fail("is a feature without a surface");
    const double area = f.at("area").number(0);
    const JsonField faces = f.at("faces");
    std::vector<int> ids;
    for (std::size_t k = 0; k < faces.size(); ++k)
      ids.push_back(static_cast<int>(faces.at(k).integer(0, m.cad_faces - 1)));
    m.features.push_back({*s, area, std::move(ids), area});
  }
  const int n = static_cast<int>(m.features.size());
  const JsonField relations = j.at("relations");
  for (std::size_t i = 0; i < relations.size(); ++i) {
    const JsonField r = relations.at(i);
    if (r.size() != 5) r.fail("is not [a, b, angle, distance, adjacent]");
    const Relation x{static_cast<int>(r.at(std::size_t{0}).integer(0, n - 1)),
                     static_cast<int>(r.at(1).integer(0, n - 1)), r.at(2).number(-1, 180),
                     r.at(3).number(0), r.at(4).boolean()};
    if (x.a == x.b) r.fail("relates a feature to itself");
    m.relations.push_back(x);
  }
  m.axisymmetric = j.at("axisymmetric").boolean();
  m.spherical = j.at("spherical").boolean();
  const JsonField axis = j.at("axis");
  m.axis_point = axis.at(std::size_t{0}).vector();
  m.axis_dir = axis.at(1).vector();
  const auto samples = values_of_base64<float>(j.at("samples").text());
  const auto sample_features = values_of_base64<std::int32_t>(j.at("sample_features").text());
  if (!samples || !sample_features || samples->size() != 6 * sample_features->size())
    j.fail("has a malformed surface sample");
  for (std::size_t i = 0; i < sample_features->size(); ++i) {
    const float* v = samples->data() + 6 * i;
    m.samples.emplace_back(v[0], v[1], v[2]);
    m.sample_normals.emplace_back(v[3], v[4], v[5]);
    if (!m.samples.back().allFinite() || !m.sample_normals.back().allFinite())
      j.fail("has a sample that is not finite");
    if ((*sample_features)[i] < -1 || (*sample_features)[i] >= n)
      j.fail("has a sample on no feature of the model");
  }
  m.sample_feature = *sample_features;
  return m;
}

bool is_cad_file(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".step" || ext == ".stp" || ext == ".iges" || ext == ".igs" || ext == ".brep";
}

}  // namespace

IndexedModel describe_model(const Shape& shape, const IndexOptions& opt) {
  IndexedModel m;
  const ShapeSummary summary = shape.summary();
  m.cad_faces = summary.faces;
  const ShapeMesh mesh = tessellate(shape);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  m.diagonal = mesh.vertices.empty() ? 0 : (hi - lo).norm();
  const std::vector<FaceInfo> faces = analyze_faces(shape, 1e-6 * std::max(m.diagonal, 1e-9));
  for (const FaceInfo& f : faces) m.area += f.area;

  // One feature per surface group, largest first; slivers and free-form faces left out.
  std::map<int, Feature> groups;
  for (const FaceInfo& f : faces) {
    if (!f.surface) continue;
    auto [it, fresh] = groups.try_emplace(f.group, Feature{*f.surface, 0, {}, 0});
    it->second.weight += f.area;
    it->second.area += f.area;
    it->second.faces.push_back(f.id);
  }
  for (auto& [g, f] : groups)
    if (f.weight >= opt.sliver_fraction * m.area) m.features.push_back(std::move(f));
  std::stable_sort(m.features.begin(), m.features.end(),
                   [](const Feature& a, const Feature& b) { return a.weight > b.weight; });
  if (static_cast<int>(m.features.size()) > opt.max_features) m.features.resize(opt.max_features);

  std::vector<int> feature_of_face(faces.size(), -1);
  for (std::size_t i = 0; i < m.features.size(); ++i)
    for (int f : m.features[i].faces) feature_of_face[f] = static_cast<int>(i);
  std::set<std::pair<int, int>> adjacent;
  for (const auto& [a, b] : face_adjacency(shape)) {
    const int fa = feature_of_face[a], fb = feature_of_face[b];
    if (fa >= 0 && fb >= 0 && fa != fb) adjacent.insert({std::min(fa, fb), std::max(fa, fb)});
  }
  for (int a = 0; a < static_cast<int>(m.features.size()); ++a)
    for (int b = a + 1; b < static_cast<int>(m.features.size()); ++b) {
      const auto angle = angle_between(m.features[a].surface, m.features[b].surface);
      m.relations.push_back({a, b, angle.value_or(-1),
                             anchor_distance(m.features[a].surface, m.features[b].surface),
                             adjacent.count({a, b}) > 0});
    }
  find_axis(m);
  sample_surface(m, mesh, feature_of_face, opt.samples);
  return m;
}

IndexUpdate update_index(ModelIndex& index, const std::filesystem::path& dir,
                         const ProgressFn& progress) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(ErrorCode::kFileNotFound, dir.string() + ": not a folder");
  std::vector<fs::path> files;
  std::set<fs::path> seen_dirs{fs::canonical(dir, ec)};
  for (auto it = fs::recursive_directory_iterator(dir,
                                                  fs::directory_options::follow_directory_symlink |
                                                      fs::directory_options::skip_permission_denied,
                                                  ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    if (it->is_directory(ec)) {
      if (!seen_dirs.insert(fs::canonical(it->path(), ec)).second)
        it.disable_recursion_pending();  // a link loop
      continue;
    }
    if (it->is_regular_file(ec) && is_cad_file(it->path()))
      files.push_back(fs::absolute(it->path()).lexically_normal());
  }
  std::sort(files.begin(), files.end());

  std::map<std::string, IndexedModel> old;
  for (IndexedModel& m : index.models) old.emplace(m.path, std::move(m));
  IndexUpdate u;
  std::vector<IndexedModel> models;
  for (std::size_t i = 0; i < files.size(); ++i) {
    report_progress(progress, "indexing",
                    static_cast<double>(i) / std::max<std::size_t>(1, files.size()));
    const std::string path = files[i].string();
    const std::uintmax_t size = fs::file_size(files[i], ec);
    const std::int64_t mtime =
        static_cast<std::int64_t>(fs::last_write_time(files[i], ec).time_since_epoch().count());
    const auto it = old.find(path);
    if (it != old.end() && it->second.file_size == size && it->second.mtime == mtime) {
      ++u.unchanged;
      if (!it->second.error.empty()) ++u.failed;
      models.push_back(std::move(it->second));
      old.erase(it);
      continue;
    }
    (it != old.end() ? u.updated : u.added) += 1;
    IndexedModel m;
    try {
      m = describe_model(read_cad(files[i]), index.options);
      if (m.features.empty()) m.error = "no analytic surface to search by";
    } catch (const Error& e) {
      m = IndexedModel{};
      m.error = e.what();
    }
    if (!m.error.empty()) ++u.failed;
    m.path = path;
    m.file_size = size;
    m.mtime = mtime;
    models.push_back(std::move(m));
    if (it != old.end()) old.erase(it);
  }
  u.removed = static_cast<int>(old.size());
  index.models = std::move(models);
  report_progress(progress, "indexing", 1.0);
  return u;
}

IndexUpdate index_folder(ModelIndex& index, const std::filesystem::path& dir,
                         const std::filesystem::path& library, const ProgressFn& progress) {
  if (std::filesystem::exists(library))
    index = load_index(library);
  else {
    io::check_outputs({library}, {dir}, false);
    index = {};
  }
  const IndexUpdate update = update_index(index, dir, progress);
  save_index(index, library);
  return update;
}

void save_index(const ModelIndex& index, const std::filesystem::path& path) {
  nlohmann::json models = nlohmann::json::array();
  for (const IndexedModel& m : index.models) models.push_back(model_json(m));
  const nlohmann::json j = {{"format", kFormat},
                            {"version", ModelIndex::kVersion},
                            {"options",
                             {{"samples", index.options.samples},
                              {"sliver_fraction", index.options.sliver_fraction},
                              {"max_features", index.options.max_features}}},
                            {"models", models}};
  io::AtomicFile out(path);
  out.stream() << j.dump() << '\n';
  out.commit();
}

ModelIndex index_from_json(const nlohmann::json& doc, const std::string& where) {
  const JsonField root(doc, where);
  const auto format = doc.is_object() ? doc.find("format") : doc.end();
  if (format == doc.end() || !format->is_string() || format->get<std::string>() != kFormat)
    root.fail("is not a cloud2cad model index");
  const std::int64_t version =
      root.at("version").integer(0, std::numeric_limits<std::int64_t>::max());
  if (version != ModelIndex::kVersion)
    root.fail("index version " + std::to_string(version) + ", this cloud2cad reads version " +
              std::to_string(ModelIndex::kVersion) + ": index the folder again into a new file");
  ModelIndex index;
  const JsonField o = root.at("options");
  index.options = {
      static_cast<int>(o.at("samples").integer(0, std::numeric_limits<int>::max())),
      o.at("sliver_fraction").number(0, 1),
      static_cast<int>(o.at("max_features").integer(0, std::numeric_limits<int>::max()))};
  const JsonField models = root.at("models");
  for (std::size_t i = 0; i < models.size(); ++i)
    index.models.push_back(model_from_json(models.at(i)));
  return index;
}

ModelIndex load_index(const std::filesystem::path& path) {
  return index_from_json(read_json_file(path), path.string());
}

}  // namespace c2c::retrieve
