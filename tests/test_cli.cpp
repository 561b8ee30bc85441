// The dfpbf program end to end: exit codes, messages that name the file and key, and outputs
// that exist only for finished runs.
#include "engine/device_query.h"
#include "process_test_support.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

using Result = dfpbf::test::CommandResult;
using dfpbf::test::read_file;
using dfpbf::test::run_dfpbf;
using dfpbf::test::TempDir;

// A tiny dam break (about 300 particles) so that the program runs in a fraction of a second.
std::string tiny_scene(const std::string& solver_extra = "", const std::string& velocity = "[0, 0, 0]") {
  return R"({
  "name": "tiny",
  "particle_radius": 0.025,
  "container": {"min": [0, 0, 0], "max": [0.6, 0.3, 0.4]},
  "fluid_blocks": [{"min": [0, 0, 0], "max": [0.25, 0.3, 0.3], "velocity": )" + velocity + R"(}],
  "solver": {"method": "rdfpbf", "omega": "default", "density_error": 1e-4, "divergence_error": 1e-3,
             "min_density_iterations": 1, "max_density_iterations": 100, "min_velocity_iterations": 1,
             "max_velocity_iterations": 100, "epsilon": 1e-6, "kernel": "cubic", "viscosity": 1e-3,
             "scorr_k": 0, "scorr_n": 4, "scorr_dq": 0.2)" + solver_extra + R"(},
  "time": {"mode": "fixed", "dt": 0.005, "steps": 10}
})";
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(Cli, RunWritesMetricsAndSummaryForAFinishedRun) {
  TempDir t;
  write(t / "tiny.json", tiny_scene());
  const Result r = run_dfpbf("run " + t / "tiny.json" + " --backend cpu --quiet --out " + t / "out");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string csv = read_file(t / "out/metrics.csv");
  std::istringstream lines(csv);
  std::string header, line;
  std::getline(lines, header);
  for (const char* col : {"step", "time", "dt", "density_iterations", "velocity_iterations", "density_error_mean",
                          "density_max", "divergence_error", "velocity_max", "ms_total", "ms_grid", "ms_density"})
    EXPECT_NE(("," + header + ",").find(std::string(",") + col + ","), std::string::npos) << col;
  int rows = 0;
  while (std::getline(lines, line)) ++rows;
  EXPECT_EQ(rows, 10);
  EXPECT_TRUE(fs::exists(t / "out/run.json"));
  EXPECT_FALSE(fs::exists(t / "out/metrics.csv.partial"));
  EXPECT_NE(read_file(t / "out/run.json").find("\"complete\": true"), std::string::npos);
}

TEST(Cli, VtkFilesOnRequest) {
  TempDir t;
  write(t / "tiny.json", tiny_scene());
  const Result r = run_dfpbf("run " + t / "tiny.json" + " --backend cpu --quiet --vtk-every 5 --out " + t / "out");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"vtk/particles_000000.vtk", "vtk/particles_000005.vtk", "vtk/particles_000010.vtk"})
    EXPECT_TRUE(fs::exists(t / ("out/" + std::string(f)))) << f;
  EXPECT_EQ(read_file(t / "out/vtk/particles_000005.vtk").rfind("# vtk DataFile Version 3.0", 0), 0u);
}

TEST(Cli, BadSceneNamesFileAndKeyAndWritesNothing) {
  TempDir t;
  struct Case {
    std::string text, needle;
  };
  std::string misspelled = tiny_scene();
  misspelled.replace(misspelled.find("\"viscosity\""), 11, "\"viscosty\"");
  std::string bad_method = tiny_scene();
  bad_method.replace(bad_method.find("\"rdfpbf\""), 8, "\"sph\"");
  std::string bad_radius = tiny_scene();
  bad_radius.replace(bad_radius.find("0.025"), 5, "-0.01");
  const Case cases[] = {{misspelled, "solver.viscosty"}, {bad_method, "solver.method"},
                        {bad_radius, "particle_radius"}, {"{ not json", "line 1"}};
  int k = 0;
  for (const Case& c : cases) {
    const std::string scene = t / ("bad" + std::to_string(k) + ".json");
    const std::string out = t / ("out" + std::to_string(k++));
    write(scene, c.text);
    const Result r = run_dfpbf("run " + scene + " --backend cpu --quiet --out " + out);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(scene), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.needle), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << "a failed load must not create " << out;
  }
  const Result missing = run_dfpbf("run " + t / "nope.json" + " --quiet --out " + t / "o");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.output.find("nope.json"), std::string::npos) << missing.output;
  const Result bad_set = run_dfpbf("run " + t / "bad0.json" + " --set solver.omgea=1 --quiet --out " + t / "o");
  EXPECT_EQ(bad_set.code, 2);
}

TEST(Cli, FailedRunLeavesNoFinishedLookingOutput) {
  TempDir t;
  // Water thrown at the wall at 300 m/s escapes in the first step.
  std::string text = tiny_scene("", "[300, 0, 0]");
  text.replace(text.find("\"container\""), 0, "\"boundary\": {\"clamp\": false},\n  ");
  write(t / "fast.json", text);
  const Result r = run_dfpbf("run " + t / "fast.json" + " --backend cpu --quiet --out " + t / "out");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("step 1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("particle"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(t / "out/run.json"));
  EXPECT_FALSE(fs::exists(t / "out/metrics.csv"));
  EXPECT_TRUE(fs::exists(t / "out/metrics.csv.partial"));
}

TEST(Cli, CompareAgainstTheReferencePasses) {
  TempDir t;
  write(t / "tiny.json", tiny_scene());
  const Result r = run_dfpbf("compare " + t / "tiny.json" + " --backend cpu --steps 8");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("PASS"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("tolerance"), std::string::npos) << r.output;
}

TEST(Cli, CompareFailsWhenTheToleranceIsImpossible) {
  TempDir t;
  write(t / "tiny.json", tiny_scene());
  // float32 against float64 cannot agree to 1e-12 radii after a step of motion.
  const Result r = run_dfpbf("compare " + t / "tiny.json" + " --backend cpu --steps 3 --tolerance 1e-12");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("FAIL"), std::string::npos) << r.output;
}

TEST(Cli, BenchPrintsPhasesAndWritesCsv) {
  TempDir t;
  write(t / "tiny.json", tiny_scene());
  const Result r = run_dfpbf("bench " + t / "tiny.json" + " --backend cpu --steps 4 --warmup 1 --csv " + t / "b.csv");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* phase : {"grid", "alpha", "density", "viscosity", "wind", "divergence", "total"})
    EXPECT_NE(r.output.find(phase), std::string::npos) << phase;
  const std::string csv = read_file(t / "b.csv");
  EXPECT_NE(csv.find("density_per_iteration"), std::string::npos);
  EXPECT_NE(csv.find(",total,"), std::string::npos);
}

// The log names each body's own sample spacing, which the container's boundary.spacing does not
// change (docs/scenes.md, "Rigid bodies").
TEST(Cli, TheLogGivesEachBodysOwnSpacing) {
  const std::string scene = std::string(DFPBF_SOURCE_DIR) + "/scenes/lifebuoy_no_wind.json";
  const Result r = run_dfpbf("bench " + scene + " --backend cpu --steps 1 --warmup 0 --set particle_radius=0.05" +
                             " --set boundary.spacing=1.6 --set bodies.0.spacing=1.5 --csv /dev/null");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("body 1 'lifebuoy': dynamic, "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" boundary particles at spacing 1.5 r, "), std::string::npos) << r.output;
}

TEST(Cli, CudaBackendWithoutUsableGpuFailsClearly) {
  if (!dfpbf::query_gpus().devices.empty()) GTEST_SKIP() << "a GPU is usable here";
  TempDir t;
  write(t / "tiny.json", tiny_scene());
  const Result r = run_dfpbf("run " + t / "tiny.json" + " --backend cuda --quiet --out " + t / "out");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--backend cuda"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(t / "out"));
}

TEST(Cli, InfoListsBackends) {
  const Result r = run_dfpbf("info");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("cpu"), std::string::npos);
  EXPECT_NE(r.output.find("cuda"), std::string::npos);
}

}  // namespace
