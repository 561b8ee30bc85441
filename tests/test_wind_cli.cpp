// The dfpbf program with wind: compare passes with the wind on, run.json records the seed used
// (also one from the clock, so that the run can be repeated with it), metrics.csv marks the
// windy steps, and --set wind.enabled=false gives the run of the scene without wind.
#include "process_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using dfpbf::test::read_file;
using dfpbf::test::run_dfpbf;
using dfpbf::test::TempDir;

// A tiny dam break (about 300 particles) with pulses of 0.02 s every 0.05 s along +x.
std::string windy_scene(const std::string& seed = "3") {
  return R"({
  "name": "windy",
  "particle_radius": 0.025,
  "container": {"min": [0, 0, 0], "max": [0.6, 0.3, 0.4]},
  "fluid_blocks": [{"min": [0, 0, 0], "max": [0.25, 0.3, 0.3]}],
  "wind": {"velocity": [15, 0, -0.5], "amplitude": 3.0, "beta": 1.5, "seed": )" + seed + R"(, "noise_scale": 0.2,
           "pulse": {"period": 0.05, "width": 0.02}},
  "solver": {"method": "rdfpbf", "omega": "default", "density_error": 1e-4, "divergence_error": 1e-3,
             "min_density_iterations": 1, "max_density_iterations": 100, "min_velocity_iterations": 1,
             "max_velocity_iterations": 100, "epsilon": "default", "kernel": "cubic", "viscosity": 1e-3,
             "scorr_k": 0, "scorr_n": 4, "scorr_dq": 0.2},
  "time": {"mode": "fixed", "dt": 0.005, "steps": 10}
})";
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// The "wind" column of metrics.csv, row by row.
std::vector<std::string> wind_column(const std::string& csv) {
  const auto cells = [](const std::string& line) {
    std::vector<std::string> out;
    std::istringstream in(line);
    std::string c;
    while (std::getline(in, c, ',')) out.push_back(c);
    return out;
  };
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  const std::vector<std::string> header = cells(line);
  const auto at = std::find(header.begin(), header.end(), "wind");
  EXPECT_NE(at, header.end()) << line;
  const std::size_t k = static_cast<std::size_t>(at - header.begin());
  std::vector<std::string> out;
  while (std::getline(lines, line)) {
    const std::vector<std::string> row = cells(line);
    out.push_back(k < row.size() ? row[k] : "");
  }
  return out;
}

TEST(WindCli, CompareWithWindPasses) {
  TempDir t;
  write(t / "windy.json", windy_scene());
  const auto r = run_dfpbf("compare " + t / "windy.json" + " --backend cpu --steps 10");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("PASS"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("wind: v_hori (15, 0, -0.5) m/s"), std::string::npos) << r.output;
}

TEST(WindCli, RunRecordsTheSeedAndTheWindySteps) {
  TempDir t;
  write(t / "windy.json", windy_scene());
  const auto r = run_dfpbf("run " + t / "windy.json" + " --backend cpu --quiet --no-frames --out " + t / "out");
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json summary = nlohmann::json::parse(read_file(t / "out/run.json"));
  EXPECT_EQ(summary["wind"]["enabled"], true);
  EXPECT_EQ(summary["wind"]["seed"], 3);
  EXPECT_EQ(summary["wind"]["seed_from_clock"], false);
  EXPECT_EQ(summary["wind"]["steps_with_wind"], 4);  // steps 1-4 of 10 (middles 0.0025 .. 0.0175 s)
  const std::vector<std::string> want = {"1", "1", "1", "1", "0", "0", "0", "0", "0", "0"};
  EXPECT_EQ(wind_column(read_file(t / "out/metrics.csv")), want);
}

TEST(WindCli, ClockSeedIsRecordedAndRepeatsTheRun) {
  TempDir t;
  write(t / "windy.json", windy_scene("\"time\""));
  const auto a = run_dfpbf("run " + t / "windy.json" + " --backend cpu --quiet --no-frames --vtk-every 10 --out " +
                           t / "a");
  ASSERT_EQ(a.code, 0) << a.output;
  const nlohmann::json summary = nlohmann::json::parse(read_file(t / "a/run.json"));
  EXPECT_EQ(summary["wind"]["seed_from_clock"], true);
  const long long seed = summary["wind"]["seed"];
  EXPECT_NE(a.output.find("seed " + std::to_string(seed) + " (from the millisecond clock"), std::string::npos)
      << a.output;
  // The recorded seed, given back, gives the same particles bit for bit.
  const auto b = run_dfpbf("run " + t / "windy.json" + " --backend cpu --quiet --no-frames --vtk-every 10 --set wind.seed=" +
                           std::to_string(seed) + " --out " + t / "b");
  ASSERT_EQ(b.code, 0) << b.output;
  EXPECT_EQ(read_file(t / "a/vtk/particles_000010.vtk"), read_file(t / "b/vtk/particles_000010.vtk"));
}

TEST(WindCli, WindOffGivesTheRunWithoutWind) {
  TempDir t;
  std::string calm = windy_scene();
  calm.erase(calm.find("  \"wind\""), calm.find("  \"solver\"") - calm.find("  \"wind\""));
  write(t / "windy.json", windy_scene());
  write(t / "calm.json", calm);
  const std::string common = " --backend cpu --quiet --no-frames --vtk-every 10 --out ";
  const auto off = run_dfpbf("run " + t / "windy.json" + " --set wind.enabled=false" + common + t / "off");
  const auto none = run_dfpbf("run " + t / "calm.json" + common + t / "none");
  const auto on = run_dfpbf("run " + t / "windy.json" + common + t / "on");
  ASSERT_EQ(off.code, 0) << off.output;
  ASSERT_EQ(none.code, 0) << none.output;
  ASSERT_EQ(on.code, 0) << on.output;
  EXPECT_NE(off.output.find("wind: off"), std::string::npos) << off.output;
  const std::string v_off = read_file(t / "off/vtk/particles_000010.vtk");
  EXPECT_FALSE(v_off.empty());
  EXPECT_EQ(v_off, read_file(t / "none/vtk/particles_000010.vtk"));
  EXPECT_NE(v_off, read_file(t / "on/vtk/particles_000010.vtk"));
}

}  // namespace
