// tools/paper-tables.py: Table 1 and Table 2 rows are the means of the runs' metrics.csv files
// (written here with known values), beside the paper's numbers; an unfinished run is marked, a
// missing one says so, a file that is not a metrics.csv is refused.
#include "process_test_support.h"

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

using dfpbf::test::CommandResult;
using dfpbf::test::run_shell;
using dfpbf::test::TempDir;

const std::string kScript = "python3 " DFPBF_SOURCE_DIR "/tools/paper-tables.py ";

// A metrics.csv of the given rows (density iterations, velocity iterations, ms_density,
// density_max); every other column as dfpbf writes it, with harmless values.
void write_metrics(const std::string& dir, const char* name,
                   const std::vector<std::array<double, 4>>& rows) {
  std::filesystem::create_directories(dir);
  std::ofstream f(dir + "/" + name);
  f << "step,time,dt,density_iterations,velocity_iterations,density_error_mean,density_max,divergence_error,"
       "velocity_max,ms_total,ms_predict,ms_grid,ms_alpha,ms_density,ms_velocity,ms_viscosity,ms_wind,"
       "ms_divergence,ms_finish,wind,substeps,bounded_corrections\n";
  int step = 1;
  for (const auto& r : rows) {
    f << step << "," << step * 0.005 << ",0.005," << r[0] << "," << r[1] << ",1e-05," << r[3] << ",nan,1,9,0,0,0,"
      << r[2] << ",0,0,0,0,0,0,1,0\n";
    ++step;
  }
}

TEST(PaperTablesScript, RowsAreTheMeansOfTheRuns) {
  TempDir t;
  write_metrics(t / "table1-rdfpbf-1e-4", "metrics.csv", {{8, 1, 0.3, 1.002}, {10, 2, 0.5, 1.004}});
  write_metrics(t / "table2-pbf-35k", "metrics.csv", {{11, 0, 0.4, 1.001}, {13, 0, 0.6, 1.003}, {12, 0, 0.5, 1.002}});
  write_metrics(t / "table2-rdfpbf-35k", "metrics.csv.partial", {{9, 1, 0.2, 1.001}});
  const CommandResult r = run_shell(kScript + t.path().string() + " --card 'Test card' --commit abc1234");
  ASSERT_EQ(r.code, 0) << r.output;
  // rDFPBF at 0.01 %: density 9.0, velocity 1.5, total 10.5, beside the paper's 6.9 / 1.5 / 8.5.
  EXPECT_NE(r.output.find("| rdfpbf | 0.01 % | 9.0 | 1.5 | 10.5 | 6.9 | 1.5 | 8.5 | 1.0040 | 0 |"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("| pbf | 0.01 % | not run |"), std::string::npos) << r.output;
  // Table 2 at 34.8k: PBF 0.50 ms (12 iterations), the unfinished rDFPBF run marked.
  EXPECT_NE(r.output.find("| 34.8k | 0.50 (594.73) | not run (401.9) | 0.20 (stopped after 1 steps) (363.1) | 12.0 / - / 9.0 |"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("Test card, commit abc1234"), std::string::npos) << r.output;
}

TEST(PaperTablesScript, RefusesWhatIsNotAMetricsFile) {
  TempDir t;
  std::filesystem::create_directories(t / "table1-pbf-1e-4");
  std::ofstream(t / "table1-pbf-1e-4/metrics.csv") << "a,b\n1,2\n";
  const CommandResult r = run_shell(kScript + t.path().string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("not a dfpbf metrics.csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("table1-pbf-1e-4"), std::string::npos) << r.output;
  const CommandResult missing = run_shell(kScript + t.path().string() + "/nowhere");
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.output.find("no such folder"), std::string::npos) << missing.output;
}

}  // namespace
