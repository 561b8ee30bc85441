// tools/bench-table.py: the markdown rows it makes from `dfpbf bench --csv` carry the CSV's own
// figures (checked against the CSV, read here independently), and a file that is not such a CSV
// is refused by name, line and column.
#include "process_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using dfpbf::test::CommandResult;
using dfpbf::test::read_file;
using dfpbf::test::run_dfpbf;
using dfpbf::test::run_shell;
using dfpbf::test::TempDir;

const std::string kScript = "python3 " DFPBF_SOURCE_DIR "/tools/bench-table.py ";

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string part; std::getline(in, part, sep);) out.push_back(part);
  return out;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// A markdown row's cells, without the outer bars.
std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  for (const std::string& c : split(row.substr(1, row.rfind('|') - 1), '|')) out.push_back(trim(c));
  return out;
}

std::string without_commas(std::string s) {
  s.erase(std::remove(s.begin(), s.end(), ','), s.end());
  return s;
}

TEST(BenchTableScript, RowsCarryTheFiguresOfTheBenchCsv) {
  TempDir t;
  const CommandResult bench = run_dfpbf("bench " DFPBF_SOURCE_DIR "/scenes/default.json --backend cpu --steps 3 "
                                        "--warmup 1 --csv " + t / "b.csv");
  ASSERT_EQ(bench.code, 0) << bench.output;

  // The CSV, read here: phase -> median, and the run's counts from its first data line.
  const std::vector<std::string> lines = split(read_file(t / "b.csv"), '\n');
  ASSERT_GE(lines.size(), 2u);
  const std::vector<std::string> header = split(lines[0], ',');
  auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return std::size_t(it - header.begin());
  };
  std::map<std::string, double> median;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    if (lines[k].empty()) continue;
    const auto f = split(lines[k], ',');
    median[f.at(col("phase"))] = std::stod(f.at(col("median_ms")));
  }
  const auto first = split(lines[1], ',');
  const long fluid = std::stol(first.at(col("fluid_particles")));
  const long boundary = std::stol(first.at(col("boundary_particles")));
  const double iterations = std::stod(first.at(col("mean_density_iterations")));

  const CommandResult r = run_shell(kScript + t / "b.csv" + " " + t / "b.csv");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<std::string> out = split(r.output, '\n');
  ASSERT_EQ(out.size(), 4u) << r.output;  // header, rule, a row a file
  EXPECT_EQ(out[2], out[3]);
  const std::vector<std::string> c = cells(out[2]);
  ASSERT_EQ(c.size(), cells(out[0]).size()) << r.output;
  EXPECT_EQ(c[0], "b.csv");
  EXPECT_EQ(c[1].rfind("cpu", 0), 0u) << c[1];
  EXPECT_EQ(std::stol(without_commas(c[2])), fluid);
  EXPECT_EQ(std::stol(without_commas(c[3])), boundary);
  EXPECT_EQ(c[4], "3");
  // Printed to 4 significant digits: a relative difference below 5e-4.
  auto near = [](const std::string& printed, double value) {
    return std::fabs(std::stod(printed) - value) <= 5e-4 * std::fabs(value);
  };
  EXPECT_TRUE(near(c[5], median.at("total"))) << c[5] << " vs " << median.at("total");
  EXPECT_TRUE(near(c[6], iterations)) << c[6];
  EXPECT_TRUE(near(c[7], median.at("density_per_iteration"))) << c[7];
  EXPECT_TRUE(near(c[8], median.at("bare_neighbour_pass"))) << c[8];
  const double ratio = median.at("density_per_iteration") / median.at("bare_neighbour_pass");
  EXPECT_LE(std::fabs(std::stod(c[9]) - ratio), 5e-3 * ratio) << c[9];
  EXPECT_TRUE(near(c[10], median.at("grid"))) << c[10];
  const double rate = fluid / (median.at("total") * 1e-3);
  EXPECT_LE(std::fabs(std::stod(c[11]) - rate), 5e-3 * rate) << c[11];

  // The one-line form tools/gpu-check.sh prints: the label, the counts and the step to 3 decimals.
  const CommandResult line = run_shell(kScript + "--summary-line cpu-default " + t / "b.csv");
  ASSERT_EQ(line.code, 0) << line.output;
  std::istringstream words(line.output);
  std::string label, w_fluid, w_bnd, w_step;
  long n_fluid = 0, n_bnd = 0;
  double step = 0;
  words >> label >> w_fluid >> n_fluid >> w_bnd >> n_bnd >> w_step >> step;
  EXPECT_EQ(label, "cpu-default");
  EXPECT_EQ(n_fluid, fluid);
  EXPECT_EQ(n_bnd, boundary);
  EXPECT_EQ(w_step, "step");
  EXPECT_LE(std::fabs(step - median.at("total")), 5e-4 + 1e-9) << line.output;
  EXPECT_EQ(run_shell(kScript + "--summary-line only-a-label").code, 2);
}

TEST(BenchTableScript, RefusesWhatIsNotABenchCsvByFileLineAndColumn) {
  TempDir t;
  const std::string head = "scene,backend,method,fluid_particles,boundary_particles,steps,phase,median_ms,"
                           "mean_ms,mean_density_iterations,mean_velocity_iterations\n";
  std::ofstream(t / "word.csv") << head << "s,cpu,rdfpbf,10,20,3,grid,0.5,0.5,2,1\n"
                                << "s,cpu,rdfpbf,10,20,3,total,fast,1,2,1\n";
  CommandResult r = run_shell(kScript + t / "word.csv");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(t / "word.csv" + ": line 3, column median_ms: expected a number, got 'fast'"),
            std::string::npos) << r.output;

  std::ofstream(t / "no-total.csv") << head << "s,cpu,rdfpbf,10,20,3,grid,0.5,0.5,2,1\n";
  r = run_shell(kScript + t / "no-total.csv");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no row for the phase 'total'"), std::string::npos) << r.output;

  std::ofstream(t / "other.csv") << "a,b\n1,2\n";
  r = run_shell(kScript + t / "other.csv");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no column 'backend'"), std::string::npos) << r.output;

  r = run_shell(kScript + t / "missing.csv");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("missing.csv: cannot read it"), std::string::npos) << r.output;
  // Nothing printed to stdout that looks like a table.
  EXPECT_EQ(r.output.find("| file |"), std::string::npos) << r.output;
}

}  // namespace
