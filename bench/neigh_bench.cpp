// Read a 1M-point binary PLY, build kNN (k = 16), estimate and orient normals: cloud2cad against
// CGAL (read_points, pca_estimate_normals, mst_orient_normals) on the same file, same k.
//
//   neigh_bench [--points N] [google-benchmark flags]   timings (use --benchmark_repetitions)
//   neigh_bench --memory c2c|cgal FILE                   one full run; prints peak RSS per point
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <optional>
#include <random>

#include "c2c/io/read_scan.h"
#include "c2c/io/write_ply.h"
#include "c2c/neigh/knn_index.h"
#include "c2c/neigh/neighborhoods.h"
#include "c2c/neigh/normals.h"

#ifdef C2C_BENCH_WITH_CGAL
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/read_points.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/pca_estimate_normals.h>
#include <CGAL/property_map.h>
#endif

namespace {

constexpr int kK = 16;
std::filesystem::path g_file;

// A torus (R = 1, r = 0.35) with Gaussian noise of 0.1% of its diagonal along the normal.
void write_scan(const std::filesystem::path& path, std::size_t n) {
  c2c::PointCloud c;
  c.positions.resize(n);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0, 2 * std::numbers::pi);
  std::normal_distribution<double> g(0, 0.001 * 2 * std::sqrt(2.0) * 1.35);
  const double big = 1.0, small = 0.35;
  for (auto& p : c.positions) {
    double a, b;
    do {  // area-uniform: accept by the local circumference
      a = u(rng);
      b = u(rng);
    } while (std::uniform_real_distribution<double>(0, big + small)(rng) >
             big + small * std::cos(b));
    const double r = small + g(rng);
    p = {(big + r * std::cos(b)) * std::cos(a), (big + r * std::cos(b)) * std::sin(a),
         r * std::sin(b)};
  }
  c2c::io::write_ply(path, c);
}

long peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss * 1024L;
}

// With `trace`, prints the peak resident size after each stage (bytes per point).
void c2c_pipeline_after_read(const c2c::PointCloud& cloud, bool trace = false) {
  auto mark = [&](const char* stage) {
    if (trace)
      std::cerr << "  after " << stage << ": " << peak_rss_bytes() / double(cloud.size())
                << " B/pt\n";
  };
  mark("read");
  const c2c::KnnIndex index(cloud.positions);
  mark("tree");
  const c2c::Neighborhoods g = c2c::knn_graph(cloud.positions, index, {.k = kK});
  mark("knn");
  auto normals = c2c::estimate_normals(cloud.positions, g);
  mark("normals");
  c2c::orient_normals_mst(cloud.positions, g, normals);
  mark("orientation");
  benchmark::DoNotOptimize(normals.data());
}

void BM_Read_c2c(benchmark::State& state) {
  for (auto _ : state) {
    auto c = c2c::io::read_scan(g_file);
    benchmark::DoNotOptimize(c.positions.data());
  }
}

// The stages one by one, to see where the time goes.
void BM_Stage_c2c(benchmark::State& state) {
  const c2c::PointCloud cloud = c2c::io::read_scan(g_file);
  const int stage = static_cast<int>(state.range(0));
  std::optional<c2c::KnnIndex> index;
  c2c::Neighborhoods g;
  std::vector<Eigen::Vector3d> normals;
  if (stage > 0) index.emplace(cloud.positions);
  if (stage > 1) g = c2c::knn_graph(cloud.positions, *index, {.k = kK});
  if (stage > 2) normals = c2c::estimate_normals(cloud.positions, g);
  for (auto _ : state) {
    switch (stage) {
      case 0:
        benchmark::DoNotOptimize(c2c::KnnIndex(cloud.positions).size());
        break;
      case 1:
        benchmark::DoNotOptimize(c2c::knn_graph(cloud.positions, *index, {.k = kK}).ids.data());
        break;
      case 2:
        benchmark::DoNotOptimize(c2c::estimate_normals(cloud.positions, g).data());
        break;
      case 3: {
        auto n = normals;
        c2c::orient_normals_mst(cloud.positions, g, n);
        benchmark::DoNotOptimize(n.data());
      }
    }
  }
}

void BM_KnnNormalsOrient_c2c(benchmark::State& state) {
  const c2c::PointCloud cloud = c2c::io::read_scan(g_file);
  for (auto _ : state) c2c_pipeline_after_read(cloud);
}

#ifdef C2C_BENCH_WITH_CGAL
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using PointNormal = std::pair<Kernel::Point_3, Kernel::Vector_3>;

std::vector<PointNormal> cgal_read() {
  std::vector<PointNormal> pts;
  if (!CGAL::IO::read_points(
          g_file.string(), std::back_inserter(pts),
          CGAL::parameters::point_map(CGAL::First_of_pair_property_map<PointNormal>())))
    throw std::runtime_error("CGAL could not read " + g_file.string());
  return pts;
}

void cgal_pipeline_after_read(std::vector<PointNormal>& pts) {
  const auto params = CGAL::parameters::point_map(CGAL::First_of_pair_property_map<PointNormal>())
                          .normal_map(CGAL::Second_of_pair_property_map<PointNormal>());
  CGAL::pca_estimate_normals<CGAL::Parallel_if_available_tag>(pts, kK, params);
  auto unoriented = CGAL::mst_orient_normals(pts, kK, params);
  benchmark::DoNotOptimize(unoriented);
}

void BM_Read_cgal(benchmark::State& state) {
  for (auto _ : state) {
    auto pts = cgal_read();
    benchmark::DoNotOptimize(pts.data());
  }
}

void BM_KnnNormalsOrient_cgal(benchmark::State& state) {
  const auto original = cgal_read();
  for (auto _ : state) {
    state.PauseTiming();
    auto pts = original;
    state.ResumeTiming();
    cgal_pipeline_after_read(pts);
  }
}
#endif

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::strcmp(argv[1], "--memory") == 0) {
    g_file = argv[3];
    const long before = peak_rss_bytes();
    std::size_t n = 0;
    if (std::strcmp(argv[2], "c2c") == 0) {
      const auto cloud = c2c::io::read_scan(g_file);
      n = cloud.size();
      c2c_pipeline_after_read(cloud, /*trace=*/true);
#ifdef C2C_BENCH_WITH_CGAL
    } else if (std::strcmp(argv[2], "cgal") == 0) {
      auto pts = cgal_read();
      n = pts.size();
      cgal_pipeline_after_read(pts);
#endif
    } else {
      std::cerr << "unknown system " << argv[2] << "\n";
      return 2;
    }
    const long peak = peak_rss_bytes();
    std::cout << argv[2] << " peak_rss_bytes " << peak << " baseline_bytes " << before << " points "
              << n << " bytes_per_point " << double(peak - before) / double(n) << "\n";
    return 0;
  }
  std::size_t points = 1000000;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--points") == 0 && i + 1 < argc) {
      points = std::stoul(argv[++i]);
      continue;
    }
    rest.push_back(argv[i]);
  }
  const auto dir = std::filesystem::temp_directory_path() / "c2c-bench";
  std::filesystem::create_directories(dir);
  g_file = dir / ("torus_" + std::to_string(points) + ".ply");
  if (!std::filesystem::exists(g_file)) write_scan(g_file, points);
  std::cerr << "scan: " << g_file << "\n";
  benchmark::RegisterBenchmark("read_binary_ply/c2c", BM_Read_c2c)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("knn_normals_orient/c2c", BM_KnnNormalsOrient_c2c)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("stage/c2c", BM_Stage_c2c)
      ->ArgName("tree0_knn1_normals2_orient3")
      ->DenseRange(0, 3)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
#ifdef C2C_BENCH_WITH_CGAL
  benchmark::RegisterBenchmark("read_binary_ply/cgal", BM_Read_cgal)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("knn_normals_orient/cgal", BM_KnnNormalsOrient_cgal)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
#endif
  int rargc = static_cast<int>(rest.size());
  benchmark::Initialize(&rargc, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
