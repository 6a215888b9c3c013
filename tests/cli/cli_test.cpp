// End-to-end tests of the cloud2cad command line: outputs, exit codes, and no partial files.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "c2c/brep/shape.h"
#include "c2c/core/palette.h"
#include "c2c/io/read_scan.h"
#include "c2c/io/write_ply.h"
#include "c2c/synth/sample_surface.h"
#include "cli/cli_run.h"
#include "test_util.h"

namespace c2c {
namespace {

std::string cube_off() {
  return "OFF\n8 12 0\n0 0 0\n2 0 0\n0 3 0\n2 3 0\n0 0 4\n2 0 4\n0 3 4\n2 3 4\n"
         "3 0 2 3\n3 0 3 1\n3 4 5 7\n3 4 7 6\n3 0 1 5\n3 0 5 4\n3 2 6 7\n3 2 7 3\n"
         "3 0 4 6\n3 0 6 2\n3 1 3 7\n3 1 7 5\n";
}

TEST(Cli, InfoJson) {
  test::TempDir dir;
  std::string xyz;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j)
      xyz += std::to_string(0.1 * i) + " " + std::to_string(0.1 * j) + " 1\n";
  const auto f = test::write_file(dir / "plane.xyz", xyz);
  const CliRun r = run("info --json " + f.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points"], 900);
  // A flat grid, step 0.1, that to_string's six decimals write exactly: spacing, noise and
  // diagonal are exact up to rounding, far under 1e-6.
  EXPECT_NEAR(j["spacing"].get<double>(), 0.1, 1e-6);
  EXPECT_LT(j["noise"].get<double>(), 1e-6);
  EXPECT_NEAR(j["diagonal"].get<double>(), std::sqrt(2.0) * 2.9, 1e-6);
}

TEST(Cli, ConvertFacetedClosedMeshToStepSolid) {
  test::TempDir dir;
  const auto in = test::write_file(dir / "cube.off", cube_off());
  const auto out = dir / "cube.step";
  const CliRun r = run("convert " + in.string() + " --faceted -o " + out.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("closed solid"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;  // OCCT's own chatter stays silent
  const ShapeSummary s = read_cad(out).summary();
  EXPECT_EQ(s.faces, 12);
  EXPECT_EQ(s.solids, 1);
  // 2 x 3 x 4, exact for plane faces, in metres (a scan 5.4 units across, no unit given) read
  // back in millimetres; 1e-6 relative covers the reals as STEP prints them (~13 digits).
  EXPECT_NEAR(s.volume, 24.0e9, 24.0e9 * 1e-6);
  // In the unit given.
  const CliRun mm =
      run("convert " + in.string() + " --faceted --unit MM -f -o " + out.string(), dir);
  ASSERT_EQ(mm.code, 0) << mm.err;
  EXPECT_NEAR(read_cad(out).summary().volume, 24.0, 24.0 * 1e-6);
}

TEST(Cli, ConvertFacetedOrganisedExampleKeepsTriangleCount) {
  test::TempDir dir;
  const auto scan =
      std::filesystem::path(__FILE__).parent_path() / "../../examples/boxes_kinect.ply";
  const auto out = dir / "boxes.brep";
  const CliRun r = run("convert " + scan.string() + " --faceted -v -o " + out.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  // "triangulated the 78 x 90 grid: N triangles" then "wrote ...: N faces"
  const auto t = r.err.find("grid: ");
  ASSERT_NE(t, std::string::npos) << r.err;
  const long triangles = std::stol(r.err.substr(t + 6));
  // A full grid has 77 x 89 x 2 = 13,706; depth jumps and missing returns take some. 10,000 is
  // a regression floor (measured above it here), not derived.
  EXPECT_GT(triangles, 10000);
  EXPECT_EQ(read_cad(out).summary().faces, triangles);
}

// The bundled Kinect scene (two boxes on a table): the table is the support, each box an object,
// a part of its own in the STEP assembly; the objects' labels cover every pixel of the range
// image; --single-part converts the scan as one part, as before scenes.
TEST(Cli, ConvertSceneWritesOneNamedPartPerObject) {
  test::TempDir dir;
  const auto scan =
      std::filesystem::path(__FILE__).parent_path() / "../../examples/boxes_kinect.ply";
  const auto step = dir / "boxes.step", report = dir / "boxes.json",
             objects = dir / "boxes.objects.txt";
  CliRun r = run("convert " + scan.string() + " -o " + step.string() + " --report " +
                     report.string() + " --object-labels " + objects.string() + " --quiet",
                 dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rep = nlohmann::json::parse(std::ifstream(report));
  ASSERT_TRUE(rep.contains("support")) << rep["solid"].dump();
  const int support = rep["support"]["face"].get<int>();
  EXPECT_EQ(rep["faces"][support]["type"], "plane");
  ASSERT_EQ(rep["objects"].size(), 2u);
  std::vector<std::size_t> count(2, 0);
  std::size_t lines = 0;
  std::ifstream in(objects);
  for (int o; in >> o; ++lines) {
    ASSERT_GE(o, -2);
    ASSERT_LT(o, 2);
    if (o >= 0) ++count[o];
  }
  EXPECT_EQ(lines, 78u * 90u);  // every pixel of the grid
  for (int o = 0; o < 2; ++o) {
    EXPECT_EQ(count[o], rep["objects"][o]["points"].get<std::size_t>());
    for (const auto& f : rep["objects"][o]["faces"]) EXPECT_NE(f.get<int>(), support);
  }
  std::ifstream text(step);
  const std::string written((std::istreambuf_iterator<char>(text)), {});
  std::size_t named = 0;
  for (const char* name : {"'object-1'", "'object-2'"})
    named += written.find(name) != std::string::npos;
  // An object whose faces all lack a surface has no part; these two boxes have planes.
  EXPECT_EQ(named, 2u);
  r = run("convert " + scan.string() + " -o " + step.string() + " --report " + report.string() +
              " --single-part --force --quiet",
          dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(std::ifstream(report)).contains("objects"));
}

TEST(Cli, ErrorsHaveExitCodesAndLeaveNoOutput) {
  test::TempDir dir;
  const auto out = dir / "o.step";
  CliRun r = run("convert " + (dir / "absent.ply").string() + " --faceted -o " + out.string(), dir);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("absent.ply: no such file"), std::string::npos) << r.err;

  const auto bad = test::write_file(dir / "bad.xyz", "1 2 3\n4 x 6\n");
  r = run("info " + bad.string(), dir);
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("bad.xyz: line 2"), std::string::npos) << r.err;

  const auto cloud = test::write_file(dir / "cloud.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 1\n");
  r = run("convert " + cloud.string() + " --faceted -o " + out.string(), dir);
  EXPECT_EQ(r.code, 5) << r.err;  // a bare cloud has no triangles
  EXPECT_FALSE(std::filesystem::exists(out));

  r = run("convert " + cloud.string() + " -o " + (dir / "o.dwg").string() + " --faceted", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  // Every usage error is 2, as the README promises (CLI11's own codes are 105-109).
  for (const std::string& args :
       {std::string("info"), "info --no-such-flag " + cloud.string(),
        "--threads -1 info " + cloud.string(), std::string("no-such-command")}) {
    r = run(args, dir);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
  }
  r = run("--help", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  // Nothing but the inputs is left in the folder.
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_TRUE(e.path().extension() == ".xyz") << e.path();
}

TEST(Cli, TwoOutputsNamingOneFileAreRefusedBeforeAnyWork) {
  test::TempDir dir;
  const auto in = test::write_file(dir / "cube.off", cube_off());
  const auto step = dir / "a.step";
  const auto same = dir.path() / "." / "a.step";  // the same file, spelt another way
  const CliRun r =
      run("convert " + in.string() + " -o " + step.string() + " --report " + same.string(), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("named for two outputs"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(step));
}

TEST(Cli, ReadsAScanFromStandardInput) {
  test::TempDir dir;
  std::string xyz;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 4; ++j) xyz += std::to_string(i) + " " + std::to_string(j) + " 0\n";
  const auto f = test::write_file(dir / "p.xyz", xyz);
  const CliRun r = run("info --json - < " + f.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["points"], 20);
  const CliRun empty = run("info - < /dev/null", dir);
  EXPECT_EQ(empty.code, 4) << empty.err;
  EXPECT_NE(empty.err.find("standard input is empty"), std::string::npos) << empty.err;
}

// A write cut short by the file size limit (as a full disk would) is an I/O failure: exit 7, no
// file under the output's name, nothing left beside it, the input untouched. The STEP file of the
// cube and its BREP file are over 2 kB; the limit is 2 kB.
TEST(Cli, OutputCutShortByTheFileSizeLimitLeavesNothing) {
  test::TempDir dir;
  const auto in = test::write_file(dir / "cube.off", cube_off());
  for (const char* ext : {".step", ".brep"}) {
    const auto out = dir / (std::string("cube") + ext);
    const std::string rc =
        shell_output("ulimit -f 2 && " + std::string(C2C_CLI) + " convert " + in.string() +
                     " --faceted --quiet -o " + out.string() + "; echo rc=$?");
    EXPECT_NE(rc.find("rc=7"), std::string::npos) << ext << ": " << rc;
    EXPECT_FALSE(std::filesystem::exists(out)) << ext;
  }
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename(), "cube.off") << "left behind: " << e.path();
  std::ifstream f(in);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(f), {}), cube_off());
}

// `kill -9` while an output is being written: nothing is left under its final name (the writer
// fills a temporary file beside it and renames it when complete), the outputs finished before it
// are whole, and the scan is untouched. The conversion (at the lowest priority, so that the
// watcher keeps up) is killed the moment inotify says the Nth temporary file appeared (the STEP
// first, then the labels); a run is conclusive when that file is still a temporary one once the
// process is gone, and is tried again (five times at most) when the rename came first.
TEST(Cli, KilledWhileWritingLeavesNoPartialOutputUnderItsName) {
  test::TempDir dir;
  const auto scan = dir / "cb.ply";
  ASSERT_EQ(run("synth counterbore -o " + scan.string() +
                    " --points 60000 --noise 0.002 --seed 3 --quiet",
                dir)
                .code,
            0);
  const auto scan_bytes = std::filesystem::file_size(scan);
  const auto temporary = [](const std::string& name) {
    return name.find(".c2c-tmp-") != std::string::npos;
  };
  for (int nth = 1; nth <= 2; ++nth) {
    bool conclusive = false;
    for (int attempt = 0; attempt < 5 && !conclusive; ++attempt) {
      test::TempDir out;
      const auto step = out / "cb.step", labels = out / "cb.labels", report = out / "cb.json";
      const int watch = inotify_init1(IN_CLOEXEC);  // file creations in `out`, none missed
      ASSERT_GE(watch, 0);
      ASSERT_GE(inotify_add_watch(watch, out.path().c_str(), IN_CREATE), 0);
      const pid_t pid = fork();
      ASSERT_GE(pid, 0);
      if (pid == 0) {
        if (nice(19) == -1) _exit(126);
        execl(C2C_CLI, C2C_CLI, "convert", scan.c_str(), "-o", step.c_str(), "--labels",
              labels.c_str(), "--report", report.c_str(), "--quiet", static_cast<char*>(nullptr));
        _exit(127);
      }
      std::set<std::string> seen;
      std::filesystem::path target;  // the Nth temporary file
      int status = 0;
      for (;;) {
        pollfd p{watch, POLLIN, 0};
        if (poll(&p, 1, 50) > 0) {
          alignas(inotify_event) char buf[4096];
          const ssize_t n = read(watch, buf, sizeof buf);
          for (ssize_t at = 0; at < n;) {
            const auto* e = reinterpret_cast<const inotify_event*>(buf + at);
            const std::string name = e->len ? e->name : "";
            if (target.empty() && temporary(name) && seen.insert(name).second &&
                static_cast<int>(seen.size()) == nth)
              target = out / name;
            at += static_cast<ssize_t>(sizeof(inotify_event) + e->len);
          }
        }
        if (!target.empty()) {
          kill(pid, SIGKILL);
          waitpid(pid, &status, 0);
          break;
        }
        if (waitpid(pid, &status, WNOHANG) == pid)
          break;  // finished before the Nth temporary file showed
      }
      close(watch);
      if (target.empty()) {
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
        continue;
      }
      if (!std::filesystem::exists(target)) continue;  // renamed before the kill
      conclusive = true;
      EXPECT_EQ(std::filesystem::exists(step), nth > 1) << nth;  // the STEP is whole once renamed
      if (nth > 1) {
        EXPECT_GT(read_cad(step).summary().faces, 0);
      }
      EXPECT_FALSE(std::filesystem::exists(labels));
      EXPECT_FALSE(std::filesystem::exists(report));
    }
    EXPECT_TRUE(conclusive) << "temporary file " << nth
                            << " was never caught before its rename in five runs";
  }
  EXPECT_EQ(std::filesystem::file_size(scan), scan_bytes);
}

// The same scan and options give the same labels, byte for byte, and the same faces, whatever
// the number of threads.
TEST(Cli, SameResultWithOneThreadOrTwo) {
  test::TempDir dir;
  const auto scan = dir / "cb.ply";
  ASSERT_EQ(
      run("synth counterbore -o " + scan.string() + " --points 20000 --noise 0.002 --seed 3", dir)
          .code,
      0);
  std::string labels[2];
  nlohmann::json faces[2];
  for (int t = 1; t <= 2; ++t) {
    const auto l = dir / ("t" + std::to_string(t) + ".labels"),
               rep = dir / ("t" + std::to_string(t) + ".json");
    const CliRun r = run("--threads " + std::to_string(t) + " convert " + scan.string() + " -o " +
                             (dir / ("t" + std::to_string(t) + ".step")).string() + " --labels " +
                             l.string() + " --report " + rep.string() + " --quiet",
                         dir);
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream in(l);
    labels[t - 1].assign(std::istreambuf_iterator<char>(in), {});
    faces[t - 1] = nlohmann::json::parse(std::ifstream(rep))["faces"];
  }
  EXPECT_FALSE(labels[0].empty());
  EXPECT_EQ(labels[0], labels[1]);
  EXPECT_EQ(faces[0], faces[1]);
}

TEST(Cli, NeverOverwritesWithoutForceNorAnInput) {
  test::TempDir dir;
  const auto in = test::write_file(dir / "cube.off", cube_off());
  const auto out = test::write_file(dir / "keep.step", "precious");
  CliRun r = run("convert " + in.string() + " --faceted -o " + out.string(), dir);
  EXPECT_EQ(r.code, 6);
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  std::ifstream f(out);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(f), {}), "precious");
  r = run("convert " + in.string() + " --faceted -f -o " + out.string(), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_cad(out).summary().faces, 12);
  // The input itself is never an output, even with --force.
  const auto self = test::write_file(dir / "self.stl", "solid x\nendsolid x\n");
  r = run("convert " + self.string() + " --faceted -f -o " + self.string(), dir);
  EXPECT_EQ(r.code, 6) << r.err;
}

TEST(Cli, QuietIsQuietAndGlobalFlagsWorkAfterTheSubcommand) {
  test::TempDir dir;
  const auto in = test::write_file(dir / "cube.off", cube_off());
  const CliRun r = run("convert " + in.string() + " --faceted -o " + (dir / "c.stl").string() +
                           " --quiet --threads 1",
                       dir);
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "c.stl"));
}

TEST(Cli, FitPrintsTheFaceInTheReportSchema) {
  test::TempDir dir;
  std::mt19937_64 rng(3);
  const Surface truth = Cylinder{Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0.6, 0.8), 0.75};
  PointCloud c;
  c.positions = synth::sample_surface(truth, 0.5, 3000, 0.001 * 3, rng).points;
  io::write_ply(dir / "cyl.ply", c);
  CliRun r = run("fit --json " + (dir / "cyl.ply").string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["type"], "cylinder");
  // Noise 0.003 on 3000 points of half a cylinder: the radius scatters by about 1e-4 and the axis
  // by about 0.01 degree; 0.5% of the radius and 1 - cos 0.8 degree = 1e-4 are floors with room.
  EXPECT_NEAR(j["params"]["radius"].get<double>(), 0.75, 0.75 * 0.005);
  const auto axis = j["params"]["axis_dir"];
  EXPECT_NEAR(std::abs(axis[1].get<double>() * 0.6 + axis[2].get<double>() * 0.8), 1.0, 1e-4);
  EXPECT_EQ(j["points"], 3000);
  EXPECT_GT(j["std_errors"]["radius"].get<double>(), 0);
  EXPECT_NEAR(j["rms"].get<double>(), 0.003,
              0.0006);  // rms = sigma (0.003); 20% allows for the fit's bias

  r = run("fit --json --method seed-svd " + (dir / "cyl.ply").string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["type"], "cylinder");
  EXPECT_EQ(j["method"], "seed-svd");

  // A flat patch cannot support a torus: a clear error, exit code 5.
  PointCloud flat;
  for (int i = 0; i < 30; ++i)
    for (int k = 0; k < 30; ++k) flat.positions.emplace_back(0.1 * i, 0.1 * k, 0.0);
  io::write_ply(dir / "flat.ply", flat);
  r = run("fit --kind torus " + (dir / "flat.ply").string(), dir);
  EXPECT_EQ(r.code, 5) << r.out << r.err;
  EXPECT_NE(r.err.find("do not support a torus"), std::string::npos) << r.err;
  r = run("fit " + (dir / "flat.ply").string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("type        plane"), std::string::npos) << r.out;
}

TEST(Cli, SynthWritesScanAndGroundTruthThatEvalScoresPerfect) {
  test::TempDir dir;
  const auto scan = dir / "cb.ply";
  CliRun r =
      run("synth counterbore -o " + scan.string() + " --points 5000 --noise 0.001 --seed 4", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const PointCloud cloud = io::read_scan(scan);
  EXPECT_EQ(cloud.size(), 5000u);
  EXPECT_TRUE(cloud.has_normals());
  std::ifstream gt_in(dir / "cb.gt.txt");
  const auto truth = nlohmann::json::parse(std::ifstream(dir / "cb.gt.json"));
  // The counterbore's faces: the block's 6, the through hole's wall, the counterbore's wall and
  // floor. Its volume: planes and cylinders integrate exactly, so 1e-6 is rounding.
  EXPECT_EQ(truth["faces"].size(), 9u);
  EXPECT_NEAR(truth["volume"].get<double>(), 60 * 40 * 20 - M_PI * 36 * 20 - M_PI * (121 - 36) * 6,
              1e-6);
  // A perfect prediction: the ground-truth groups as labels, their surfaces as the report.
  std::ofstream labels(dir / "pred.txt");
  int face = 0, group = 0, lines = 0;
  while (gt_in >> face >> group) {
    labels << group << '\n';
    ++lines;
  }
  labels.close();
  EXPECT_EQ(lines, 5000);
  nlohmann::json report = {{"faces", nlohmann::json::array()}};
  for (const auto& f : truth["faces"])
    report["faces"].push_back({{"id", f["group"]}, {"type", f["type"]}, {"params", f["params"]}});
  std::ofstream(dir / "pred.json") << report.dump();
  // The library part itself as the "produced solid".
  r = run("models " + dir.path().string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("eval --json --truth " + (dir / "cb.gt.txt").string() + " --labels " +
              (dir / "pred.txt").string() + " --report " + (dir / "pred.json").string() +
              " --model counterbore --solid " + (dir / "counterbore.step").string(),
          dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto m = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(m["mean_iou"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(m["type_accuracy"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(m["position_error"].get<double>(), 0.0);
  EXPECT_TRUE(m["solid"]["valid"].get<bool>());
  // The part against itself through STEP (~13 digits): the volume agrees to rounding. Distances
  // to the tangent planes leave only curvature between samples ~0.3 mm apart, ~1e-4 of the
  // diagonal at p95; 1e-3 is ten times that and still fails if the distance fell back to
  // point-to-point between the two samplings (about 6e-3).
  EXPECT_LT(m["solid"]["volume_error"].get<double>(), 1e-9);
  EXPECT_LT(m["solid"]["distance"]["p95"].get<double>(), 1e-3);
  EXPECT_EQ(m["solid"]["face_ratio"].get<double>(), 1.0);
  // Labels of the wrong length are an error naming both counts.
  std::ofstream(dir / "short.txt") << "0\n1\n";
  r = run(
      "eval --truth " + (dir / "cb.gt.txt").string() + " --labels " + (dir / "short.txt").string(),
      dir);
  EXPECT_EQ(r.code, 5);
  EXPECT_NE(r.err.find("5000 ground-truth labels but 2 predicted"), std::string::npos) << r.err;
}

// The main job end to end: a scan of a counterbored block becomes one closed, valid solid with
// exact edges and snapped relations; the report says so; FreeCAD opens the STEP and agrees.
TEST(Cli, ConvertMakesAClosedSolidThatFreeCadOpens) {
  test::TempDir dir;
  const auto scan = dir / "cb.ply";
  CliRun r =
      run("synth counterbore -o " + scan.string() + " --points 40000 --noise 0.002 --seed 5", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto truth = nlohmann::json::parse(std::ifstream(dir / "cb.gt.json"));
  const double volume = truth["volume"].get<double>();
  const auto step = dir / "cb.step", report = dir / "cb.json", labels = dir / "cb.labels";
  r = run("convert " + scan.string() + " -o " + step.string() + " --report " + report.string() +
              " --labels " + labels.string() + " --reestimate-normals",
          dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rep = nlohmann::json::parse(std::ifstream(report));
  EXPECT_TRUE(rep["solid"]["closed"].get<bool>()) << rep["solid"].dump();
  EXPECT_TRUE(rep["solid"]["valid"].get<bool>());
  // Noise 0.002 of the diagonal on faces of thousands of points puts each plane within about
  // 0.0001 of the diagonal: far under 1% of the volume, which is a floor with room.
  EXPECT_NEAR(rep["solid"]["volume"].get<double>(), volume, 0.01 * volume);
  // The counterbore's 9 faces (see SynthWritesScanAndGroundTruthThatEvalScoresPerfect).
  EXPECT_EQ(rep["faces"].size(), 9u);
  EXPECT_GE(rep["relations"].size(), 8u);  // floor: parallel and perpendicular walls, coaxial bores
  ASSERT_FALSE(rep["edges"].empty());
  for (const auto& e : rep["edges"]) EXPECT_NE(e["kind"].get<std::string>(), "approximate");
  for (const char* stage : {"read", "segmentation", "snapping", "solid", "export", "total"})
    EXPECT_TRUE(rep["timings"].contains(stage)) << stage;
  EXPECT_EQ(rep["solid"]["principal_moments"].size(), 3u);
  // Faces named and coloured by kind in the STEP file (XDE).
  std::ifstream in(step);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("'F0 "), std::string::npos);
  // ... in the one palette's kind colours (as the HTML report shows kinds), the planes' among them.
  const std::regex rgb(R"(COLOUR_RGB\('[^']*',([^,]+),([^,]+),([^)]+)\))");
  int colours = 0;
  bool plane = false;
  for (std::sregex_iterator m(text.begin(), text.end(), rgb), end; m != end; ++m, ++colours) {
    const Colour c{std::stod((*m)[1]), std::stod((*m)[2]), std::stod((*m)[3])};
    auto near = [&c](const Colour& k) {  // sRGB to OCCT's linear float and back
      return std::abs(c[0] - k[0]) + std::abs(c[1] - k[1]) + std::abs(c[2] - k[2]) < 1e-5;
    };
    bool known = false;
    for (const char* kind : {"plane", "cylinder", "sphere", "cone", "torus", "bspline"})
      known = known || near(kind_colour(kind));
    EXPECT_TRUE(known) << (*m)[0];
    plane = plane || near(kind_colour("plane"));
  }
  EXPECT_GT(colours, 0);
  EXPECT_TRUE(plane);
  // A real client: FreeCAD (Debian's freecad, installed by scripts/setup).
  const std::string out = shell_output("C2C_STEP=" + step.string() + " freecadcmd " +
                                       C2C_SOURCE_DIR + "/tests/cli/freecad_check.py");
  const auto at = out.find("C2C_RESULT");
  ASSERT_NE(at, std::string::npos) << "freecadcmd printed: " << out;
  std::istringstream line(out.substr(at + 10));
  int solids = 0, valid = 0, closed = 0, faces = 0;
  double fc_volume = 0;
  line >> solids >> valid >> closed >> fc_volume >> faces;
  EXPECT_EQ(solids, 1);
  EXPECT_EQ(valid, 1);
  EXPECT_EQ(closed, 1);
  // FreeCAD reads the solid report.json describes (to the digits the STEP and the check print).
  EXPECT_NEAR(fc_volume, rep["solid"]["volume"].get<double>(), 1e-6 * volume);
  EXPECT_EQ(faces, 9);
}

// A part whose solid the repair cannot finish (a rounded block's faces left in pieces on four
// surfaces, still invalid after ShapeFix_Shape): the conversion still ends with a STEP, the report
// says what the repair did, and it calls nothing a solid: an invalid solid is never closed, so the
// model is the open faces, and the STEP holds no solid either. (A crash or hang of the repair
// itself is GuardedOcct's unit test: no input known today crashes OCCT 7.6's repair.)
TEST(Cli, ConvertWhoseRepairFailsSaysSoAndWritesWhatItHas) {
  test::TempDir dir;
  const auto scan = dir / "rb.ply";
  CliRun r = run("synth rounded_block -o " + scan.string() +
                     " --views 3 --resolution 288,288 --noise 0.002 --seed 4",
                 dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto step = dir / "rb.step", report = dir / "rb.json";
  r = run("convert " + scan.string() + " -o " + step.string() + " --report " + report.string(),
          dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rep = nlohmann::json::parse(std::ifstream(report));
  EXPECT_GE(rep["faces"].size(), 20u) << rep["solid"].dump();  // 26 true faces
  const nlohmann::json& solid = rep["solid"];
  ASSERT_NE(solid.value("repair", "").find("still invalid"), std::string::npos) << solid.dump();
  const ShapeSummary s = read_cad(step).summary();
  EXPECT_GT(s.faces, 0);
  EXPECT_EQ(s.valid, solid["valid"].get<bool>()) << solid.dump();
  EXPECT_FALSE(solid["closed"].get<bool>()) << solid.dump();
  EXPECT_EQ(solid["solids"].get<int>(), 0) << solid.dump();
  EXPECT_EQ(s.solids, 0);
  EXPECT_FALSE(solid.value("note", "").empty()) << solid.dump();
}

}  // namespace
}  // namespace c2c
