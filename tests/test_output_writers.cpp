// The output writers: metrics.csv, legacy binary VTK and the output directory.
#include "io/metrics_writer.h"
#include "io/output_dir.h"
#include "io/vtk_writer.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace dfpbf;

namespace {

// A fresh directory per test, named after the test and the process so parallel ctest runs
// cannot collide; removed afterwards.
class OutputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("dfpbf_" + std::string(info->test_suite_name()) + "_" + info->name() +
                                        "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    // Restore permissions a test may have taken away, so the directory can be removed.
    fs::permissions(dir_ / "ro", fs::perms::owner_all, ec);
    fs::remove_all(dir_, ec);
  }
  std::string p(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

StepReport sample_report(long step) {
  StepReport r;
  r.step = step;
  r.time = 0.1 * static_cast<double>(step) + 1.0 / 3.0;
  r.dt = 1e-3 / 7.0;
  r.density_iterations = 3 + static_cast<int>(step);
  r.velocity_iterations = 2;
  r.density_error = 1.2345678901234567e-4;
  r.density_max = 1.0 + 1e-12 * static_cast<double>(step);
  r.divergence_error = step % 2 ? std::nan("") : 3.14159e-7;
  r.velocity_max = 2.718281828459045;
  for (int i = 0; i < kPhaseCount; ++i) r.ms[i] = 0.01 * (i + 1) + 1e-9 * static_cast<double>(step);
  r.ms_total = 123.456789012345;
  r.wind = step % 3 == 0;
  return r;
}

// Compares a parsed double with the written one; "nan" must read back as NaN.
void expect_double(const std::string& text, double want, const std::string& col) {
  if (std::isnan(want)) {
    EXPECT_EQ(text, "nan") << col;
  } else {
    // strtod, not stod: stod throws on the ERANGE that strtod reports for denormals.
    char* end = nullptr;
    const double got = std::strtod(text.c_str(), &end);
    EXPECT_EQ(*end, '\0') << col << " = " << text;
    EXPECT_EQ(got, want) << col << " = " << text;
  }
}

}  // namespace

// ---------------------------------------------------------------- metrics.csv

using OutputMetrics = OutputTest;

TEST_F(OutputMetrics, HeaderHasAllColumnsInOrder) {
  std::vector<std::string> want = {"step",        "time",           "dt",          "density_iterations",
                                   "velocity_iterations", "density_error_mean", "density_max",
                                   "divergence_error", "velocity_max", "ms_total"};
  for (int i = 0; i < kPhaseCount; ++i) want.push_back(std::string("ms_") + phase_name(static_cast<Phase>(i)));
  EXPECT_EQ(want.back(), "ms_finish");
  want.push_back("wind");
  want.push_back("substeps");
  want.push_back("bounded_corrections");
  EXPECT_EQ(MetricsWriter::columns(), want);

  {
    MetricsWriter w(p("metrics.csv"));
    w.finish();
  }
  const auto l = lines(read_file(p("metrics.csv")));
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(split(l[0], ','), want);
}

TEST_F(OutputMetrics, RowsParseBackExactlyIncludingNan) {
  std::vector<StepReport> reports;
  for (long s = 1; s <= 120; ++s) reports.push_back(sample_report(s));
  reports[4].density_error = std::numeric_limits<double>::quiet_NaN();
  reports[5].velocity_max = -std::numeric_limits<double>::quiet_NaN();  // printf would say "-nan"
  reports[6].dt = 5e-324;                                                // a denormal still round-trips
  {
    MetricsWriter w(p("metrics.csv"));
    for (const auto& r : reports) w.write(r);
    w.finish();
  }
  const auto l = lines(read_file(p("metrics.csv")));
  ASSERT_EQ(l.size(), reports.size() + 1);
  const auto cols = MetricsWriter::columns();
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const StepReport& r = reports[i];
    const auto f = split(l[i + 1], ',');
    ASSERT_EQ(f.size(), cols.size()) << "row " << i;
    EXPECT_EQ(std::stol(f[0]), r.step);
    expect_double(f[1], r.time, "time");
    expect_double(f[2], r.dt, "dt");
    EXPECT_EQ(std::stoi(f[3]), r.density_iterations);
    EXPECT_EQ(std::stoi(f[4]), r.velocity_iterations);
    expect_double(f[5], r.density_error, "density_error_mean");
    expect_double(f[6], r.density_max, "density_max");
    expect_double(f[7], r.divergence_error, "divergence_error");
    expect_double(f[8], r.velocity_max, "velocity_max");
    expect_double(f[9], r.ms_total, "ms_total");
    for (int k = 0; k < kPhaseCount; ++k) expect_double(f[10 + k], r.ms[k], cols[10 + k]);
    EXPECT_EQ(f[10 + kPhaseCount], r.wind ? "1" : "0");
  }
}

TEST_F(OutputMetrics, OnlyPartialUntilFinishThenOnlyFinal) {
  MetricsWriter w(p("metrics.csv"));
  for (long s = 1; s <= 60; ++s) w.write(sample_report(s));
  EXPECT_TRUE(fs::exists(p("metrics.csv.partial")));
  EXPECT_FALSE(fs::exists(p("metrics.csv")));
  // 50 rows have been flushed, so a user tailing the file sees them before the run ends.
  EXPECT_GE(lines(read_file(p("metrics.csv.partial"))).size(), 51u);
  w.finish();
  EXPECT_FALSE(fs::exists(p("metrics.csv.partial")));
  ASSERT_TRUE(fs::exists(p("metrics.csv")));
  EXPECT_EQ(lines(read_file(p("metrics.csv"))).size(), 61u);
  EXPECT_THROW(w.write(sample_report(61)), std::logic_error);
}

TEST_F(OutputMetrics, AbandonLeavesPartialAndNoFinalFile) {
  {
    MetricsWriter w(p("metrics.csv"));
    w.write(sample_report(1));
    w.abandon("solver diverged");
    EXPECT_EQ(w.abandon_reason(), "solver diverged");
  }
  EXPECT_FALSE(fs::exists(p("metrics.csv")));
  ASSERT_TRUE(fs::exists(p("metrics.csv.partial")));
  EXPECT_EQ(lines(read_file(p("metrics.csv.partial"))).size(), 2u);
}

TEST_F(OutputMetrics, DestructorAbandons) {
  {
    MetricsWriter w(p("metrics.csv"));
    w.write(sample_report(1));
  }
  EXPECT_FALSE(fs::exists(p("metrics.csv")));
  EXPECT_TRUE(fs::exists(p("metrics.csv.partial")));
}

TEST_F(OutputMetrics, UnopenablePathThrowsNamingIt) {
  const std::string bad = p("no_such_dir/metrics.csv");
  try {
    MetricsWriter w(bad);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ".partial"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------- VTK

namespace {

// A minimal legacy-VTK reader for the test: text lines, and big-endian 32-bit binary blocks.
struct VtkReader {
  std::string data;
  std::size_t pos = 0;

  std::string line() {
    const std::size_t end = data.find('\n', pos);
    if (end == std::string::npos) throw std::runtime_error("vtk: missing newline");
    std::string l = data.substr(pos, end - pos);
    pos = end + 1;
    return l;
  }
  std::uint32_t be32() {
    if (pos + 4 > data.size()) throw std::runtime_error("vtk: truncated binary block");
    const auto b = [&](int i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(data[pos + i])); };
    const std::uint32_t u = b(0) << 24 | b(1) << 16 | b(2) << 8 | b(3);  // byte swap on little-endian
    pos += 4;
    return u;
  }
  float f32() {
    const std::uint32_t u = be32();
    float v;
    std::memcpy(&v, &u, 4);
    return v;
  }
  int i32() {
    const std::uint32_t u = be32();
    int v;
    std::memcpy(&v, &u, 4);
    return v;
  }
  // Binary data ends with a newline before the next keyword.
  void end_block() {
    ASSERT_LT(pos, data.size());
    EXPECT_EQ(data[pos], '\n');
    ++pos;
  }
  std::vector<float> scalars_f(const std::string& name, std::size_t n) {
    EXPECT_EQ(line(), "SCALARS " + name + " float 1");
    EXPECT_EQ(line(), "LOOKUP_TABLE default");
    std::vector<float> v;
    for (std::size_t i = 0; i < n; ++i) v.push_back(f32());
    end_block();
    return v;
  }
};

// Bitwise float comparison, so -0.0 and NaN payloads must survive as well.
void expect_same_bits(float got, float want, const std::string& what) {
  std::uint32_t a, b;
  std::memcpy(&a, &got, 4);
  std::memcpy(&b, &want, 4);
  EXPECT_EQ(a, b) << what << ": got " << got << " want " << want;
}

}  // namespace

using OutputVtk = OutputTest;

TEST_F(OutputVtk, RoundTripsAllArraysBigEndian) {
  const std::vector<Vec3> pos = {
      {0.0f, 1.0f, 2.0f}, {-0.0f, 1e-30f, -3.5e12f}, {0.1f, 0.2f, 0.3f}, {1.0f / 3.0f, -7.25f, 65504.0f}};
  const std::vector<Vec3> vel = {
      {3.0f, 4.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, {1e-3f, 2e-3f, 3e-3f}, {-1.5f, 2.5f, -3.5f}};
  const std::vector<float> ratio = {1.0f, 0.99f, 1.0125f, 1.5f};
  const std::vector<int> ids = {7, 0, -1, 2147483647};
  const std::string file = p("frame.vtk");
  write_vtk_particles(file, pos, vel, ratio, ids);
  EXPECT_FALSE(fs::exists(file + ".partial"));

  VtkReader r{read_file(file)};
  EXPECT_EQ(r.line(), "# vtk DataFile Version 3.0");
  r.line();  // title: free text
  EXPECT_EQ(r.line(), "BINARY");
  EXPECT_EQ(r.line(), "DATASET POLYDATA");
  EXPECT_EQ(r.line(), "POINTS 4 float");
  for (const Vec3& q : pos)
    for (float c : {q.x, q.y, q.z}) expect_same_bits(r.f32(), c, "position");
  r.end_block();
  EXPECT_EQ(r.line(), "VERTICES 4 8");
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(r.i32(), 1);
    EXPECT_EQ(r.i32(), i);
  }
  r.end_block();
  EXPECT_EQ(r.line(), "POINT_DATA 4");
  EXPECT_EQ(r.line(), "VECTORS velocity float");
  for (const Vec3& q : vel)
    for (float c : {q.x, q.y, q.z}) expect_same_bits(r.f32(), c, "velocity");
  r.end_block();
  const auto speed = r.scalars_f("speed", 4);
  EXPECT_EQ(speed[0], 5.0f);
  EXPECT_EQ(speed[1], 1.0f);
  for (std::size_t i = 0; i < vel.size(); ++i) {
    const double x = vel[i].x, y = vel[i].y, z = vel[i].z;
    expect_same_bits(speed[i], static_cast<float>(std::sqrt(x * x + y * y + z * z)), "speed");
  }
  const auto got_ratio = r.scalars_f("density_ratio", 4);
  for (std::size_t i = 0; i < ratio.size(); ++i) expect_same_bits(got_ratio[i], ratio[i], "density_ratio");
  EXPECT_EQ(r.line(), "SCALARS id int 1");
  EXPECT_EQ(r.line(), "LOOKUP_TABLE default");
  for (int id : ids) EXPECT_EQ(r.i32(), id);
  r.end_block();
  EXPECT_EQ(r.pos, r.data.size()) << "trailing bytes";
}

TEST_F(OutputVtk, OptionalArraysLeftOut) {
  const std::vector<Vec3> pos = {{1.0f, 2.0f, 3.0f}, {4.0f, 5.0f, 6.0f}};
  const std::string file = p("only_points.vtk");
  write_vtk_particles(file, pos, {}, {}, {});
  VtkReader r{read_file(file)};
  for (int i = 0; i < 4; ++i) r.line();
  EXPECT_EQ(r.line(), "POINTS 2 float");
  for (const Vec3& q : pos)
    for (float c : {q.x, q.y, q.z}) expect_same_bits(r.f32(), c, "position");
  r.end_block();
  EXPECT_EQ(r.line(), "VERTICES 2 4");
  for (int i = 0; i < 4; ++i) r.i32();
  r.end_block();
  EXPECT_EQ(r.pos, r.data.size()) << "no POINT_DATA expected";

  // Only the ids: no velocity or speed section.
  write_vtk_particles(file, pos, {}, {}, {10, 20});
  const std::string text = read_file(file);
  EXPECT_EQ(text.find("velocity"), std::string::npos);
  EXPECT_EQ(text.find("speed"), std::string::npos);
  EXPECT_EQ(text.find("density_ratio"), std::string::npos);
  EXPECT_NE(text.find("POINT_DATA 2\nSCALARS id int 1\n"), std::string::npos);
}

TEST_F(OutputVtk, MismatchedSizesThrowNamingTheArray) {
  const std::vector<Vec3> pos(3, {0.0f, 0.0f, 0.0f});
  const std::string file = p("bad.vtk");
  const auto message = [&](auto&& call) -> std::string {
    try {
      call();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(no exception)";
  };
  EXPECT_NE(message([&] { write_vtk_particles(file, pos, {{1, 2, 3}}, {}, {}); }).find("velocities"),
            std::string::npos);
  EXPECT_NE(message([&] { write_vtk_particles(file, pos, {}, {1.0f, 2.0f}, {}); }).find("density_ratio"),
            std::string::npos);
  EXPECT_NE(message([&] { write_vtk_particles(file, pos, {}, {}, {1, 2, 3, 4}); }).find("ids"), std::string::npos);
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(fs::exists(file + ".partial"));
}

TEST_F(OutputVtk, UnwritablePathThrowsNamingIt) {
  const std::string file = p("missing_dir/frame.vtk");
  try {
    write_vtk_particles(file, {{0.0f, 0.0f, 0.0f}}, {}, {}, {});
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------- OutputDir

using OutputDirTest = OutputTest;

TEST_F(OutputDirTest, CreatesParentsAndJoinsPaths) {
  const std::string d = p("a/b/c");
  OutputDir out(d);
  EXPECT_TRUE(fs::is_directory(d));
  EXPECT_EQ(out.path("metrics.csv"), (fs::path(d) / "metrics.csv").string());
  EXPECT_TRUE(fs::is_empty(d)) << "the writability probe must not be left behind";
  EXPECT_FALSE(fs::exists(fs::path(d) / "vtk")) << "vtk/ only on first use";
  EXPECT_EQ(out.vtk_path(42), (fs::path(d) / "vtk" / "particles_000042.vtk").string());
  EXPECT_TRUE(fs::is_directory(fs::path(d) / "vtk"));
  EXPECT_EQ(out.vtk_path(1234567), (fs::path(d) / "vtk" / "particles_1234567.vtk").string());
  OutputDir again(d);  // an existing directory is fine
}

TEST_F(OutputDirTest, RemoveStaleRemovesEarlierRunOnly) {
  const std::string d = p("run");
  OutputDir out(d);
  for (const char* name : {"run.json", "metrics.csv", "metrics.csv.partial", "notes.txt"})
    std::ofstream(out.path(name)) << "old\n";
  const std::string frame = out.vtk_path(1);
  std::ofstream(frame) << "old\n";
  out.remove_stale();
  EXPECT_FALSE(fs::exists(out.path("run.json")));
  EXPECT_FALSE(fs::exists(out.path("metrics.csv")));
  EXPECT_FALSE(fs::exists(out.path("metrics.csv.partial")));
  EXPECT_TRUE(fs::exists(out.path("notes.txt")));
  EXPECT_TRUE(fs::exists(frame));
  out.remove_stale();  // nothing left to remove is not an error
}

TEST_F(OutputDirTest, SummaryIsWrittenWholeUnderFinalName) {
  OutputDir out(p("run"));
  const std::string json = "{\"steps\": 100, \"finished\": true}\n";
  out.write_summary("{\"old\": 1}");
  out.write_summary(json);  // replaces the earlier one
  EXPECT_EQ(read_file(out.path("run.json")), json);
  EXPECT_FALSE(fs::exists(out.path("run.json.partial")));
}

TEST_F(OutputDirTest, PathUnderRegularFileThrowsNamingIt) {
  std::ofstream(p("blocker")) << "a file, not a directory\n";
  for (const std::string& d : {p("blocker"), p("blocker/sub"), p("blocker/sub/deeper")}) {
    try {
      OutputDir out(d);
      FAIL() << "expected std::runtime_error for " << d;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(d), std::string::npos) << e.what();
    }
  }
}

TEST_F(OutputDirTest, ReadOnlyDirectoryThrows) {
  const std::string d = p("ro");
  fs::create_directories(d);
  fs::permissions(d, fs::perms::owner_read | fs::perms::owner_exec);
  // Root ignores permission bits; then there is nothing to test here.
  if (std::ofstream(fs::path(d) / "x")) GTEST_SKIP() << "running with privileges that ignore permissions";
  try {
    OutputDir out(d);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(d), std::string::npos) << e.what();
  }
}
