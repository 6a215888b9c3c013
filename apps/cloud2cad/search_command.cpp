// cloud2cad search SCAN|RESULT.json --library LIBRARY [-k 5] [--json]: which indexed model the
// scan shows and its pose (retrieve/search.h). A scan is segmented first; a report.json of an
// earlier conversion is read with the scan and labels it records.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "c2c/core/error.h"
#include "c2c/core/stopwatch.h"
#include "c2c/io/labels_file.h"
#include "c2c/pipeline/convert.h"
#include "c2c/report/conversion_report.h"
#include "c2c/retrieve/search.h"
#include "commands.h"

namespace c2c::cli {

namespace {

struct SearchArgs {
  ScanInput scan;
  std::filesystem::path library;
  int k = 5;
  bool json = false;
};

// The query from report.json: its faces, and the scan and labels it records.
retrieve::Query query_from_report(const Globals& g, const std::filesystem::path& path) {
  const report::ConversionReport rep = report::read_report(path);
  ScanInput in;
  in.path = rep.files.scan;
  const std::filesystem::path labels_path = rep.files.labels;
  if (in.path.empty() || labels_path.empty())
    throw Error(ErrorCode::kUsage,
                path.string() + ": records no scan or no labels file (convert with --labels)");
  const PointCloud cloud = in.read(g);
  const std::vector<int> labels = io::read_labels(labels_path);
  if (labels.size() != cloud.size())
    throw Error(ErrorCode::kFormat, labels_path.string() + ": " + std::to_string(labels.size()) +
                                        " labels for " + std::to_string(cloud.size()) + " points");
  std::vector<std::optional<Surface>> surfaces;
  for (const report::ReportFace& f : rep.faces) surfaces.push_back(f.surface);
  return retrieve::make_query(cloud.positions, cloud.normals, labels, surfaces, rep.spacing,
                              rep.noise, cloud.scanner_position());
}

void run_search(const Globals& g, const SearchArgs& a) {
  const retrieve::ModelIndex index = retrieve::load_index(a.library);
  Stopwatch clock;
  std::string ext = a.scan.path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const retrieve::Query q = ext == ".json" ? query_from_report(g, a.scan.path)
                                           : scan_query(a.scan.read(g), progress_bar(g));
  const double segmentation_s = clock.lap();
  retrieve::SearchOptions opt;
  opt.k = a.k;
  const retrieve::SearchResult r = retrieve::search(index, q, opt);
  const double search_s = clock.lap();

  if (a.json) {
    nlohmann::json j = retrieve::search_json(r);
    j["scan_surfaces"] = q.features.size();
    j["timings"] = {{"segmentation", segmentation_s}, {"search", search_s}};
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::ostringstream out;
  out << std::fixed << std::setprecision(3);
  if (r.results.empty())
    out << "no model of the " << r.models << " in " << a.library.string() << " explains the scan\n";
  for (std::size_t i = 0; i < r.results.size(); ++i) {
    const retrieve::Match& m = r.results[i];
    out << i + 1 << ". " << m.path << "  score " << m.score << " (scan covered " << m.coverage
        << ", model surfaces " << m.model_coverage << "), rms " << std::setprecision(4) << m.rms
        << std::setprecision(3) << (m.ambiguous ? "  AMBIGUOUS: " + m.ambiguity : std::string())
        << "\n";
    for (int row = 0; row < 3; ++row)
      out << "     [" << std::setw(9) << m.pose(row, 0) << " " << std::setw(9) << m.pose(row, 1)
          << " " << std::setw(9) << m.pose(row, 2) << " | " << std::setw(10) << m.pose(row, 3)
          << "]\n";
  }
  std::cout << out.str();
  verbose(g, std::to_string(q.features.size()) + " scan surfaces; " + std::to_string(r.candidates) +
                 " of " + std::to_string(r.models) +
                 " models given pose hypotheses; segmentation " + std::to_string(segmentation_s) +
                 " s, search " + std::to_string(search_s) + " s");
}

}  // namespace

void add_search_command(CLI::App& app, const Globals& g) {
  auto* cmd =
      app.add_subcommand("search", "Find the indexed CAD model a scan shows, with its pose");
  auto a = std::make_shared<SearchArgs>();
  a->scan.add_to(*cmd);
  cmd->add_option("-l,--library", a->library, "The index written by cloud2cad index")->required();
  cmd->add_option("-k", a->k, "How many models to list")
      ->default_val(5)
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", a->json,
                "Print JSON: a results array, best first, with poses (model to scan, 4x4)");
  cmd->callback([&g, a] { run_search(g, *a); });
}

}  // namespace c2c::cli
