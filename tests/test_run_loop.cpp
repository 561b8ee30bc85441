// The run loop of `dfpbf run` and `dfpbf bench` (host/app/run_loop.h): each observer sees
// on_start, every step once and in order, then exactly one of on_finish and on_failure; a run
// that stops early (a failed step, Ctrl-C, an observer that throws) goes through on_failure of
// every observer not yet finished, which leaves metrics.csv.partial and nothing that looks
// finished. In process, and through the program for the frames' side of it.
#include "app/run_loop.h"
#include "app/run_observers.h"
#include "engine_test_support.h"
#include "process_test_support.h"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace dfpbf;
using namespace dfpbf::app;
using dfpbf::test::TempDir;

namespace {

// A dam break of a few hundred particles, `steps` fixed steps long.
Scene small_scene(int steps) {
  Scene s = test::box_scene({0.6, 0.3, 0.4}, {0, 0, 0}, {0.25, 0.3, 0.3}, 0.025, "rdfpbf");
  s.time.steps = steps;
  return s;
}

// Water thrown at the wall at 300 m/s with nothing holding it in: it escapes in the first step.
Scene escaping_scene() {
  Scene s = small_scene(10);
  s.fluid_blocks[0].velocity = glm::dvec3(300.0, 0.0, 0.0);
  s.clamp_to_container = false;
  return s;
}

// Writes what it is told, in the log all recorders of a test share ("name:event").
class Recorder : public RunObserver {
 public:
  Recorder(std::string name, std::vector<std::string>& log) : name_(std::move(name)), log_(log) {}
  void on_start(Simulation& sim) override { log_.push_back(name_ + ":start " + std::to_string(sim.steps_done())); }
  void on_step(Simulation& sim, const StepReport& r) override {
    EXPECT_EQ(r.step, sim.steps_done()) << name_ << ": the report is of the step just done";
    log_.push_back(name_ + ":step " + std::to_string(r.step));
    if (r.step == throw_at_step) throw std::runtime_error(name_ + " cannot go on");
    if (r.step == interrupt_at_step) std::raise(SIGINT);
  }
  void on_finish(Simulation&) override {
    log_.push_back(name_ + ":finish");
    if (throw_on_finish) throw std::runtime_error(name_ + " cannot finish");
  }
  void on_failure(const RunOutcome& outcome) noexcept override {
    log_.push_back(name_ + ":failure " + outcome.reason);
    ends.push_back(outcome.end);
  }

  long throw_at_step = -1, interrupt_at_step = -1;
  bool throw_on_finish = false;
  std::vector<RunEnd> ends;

 private:
  std::string name_;
  std::vector<std::string>& log_;
};

std::vector<std::string> events_of(const std::vector<std::string>& log, const std::string& name) {
  std::vector<std::string> out;
  for (const std::string& e : log)
    if (e.rfind(name + ":", 0) == 0) out.push_back(e.substr(name.size() + 1));
  return out;
}

long lines_in(const std::string& path) {
  std::ifstream f(path);
  long n = 0;
  for (std::string line; std::getline(f, line);) ++n;
  return n;
}

extern "C" void ignore_signal(int) {}

}  // namespace

TEST(RunLoop, EachObserverSeesEveryStepOnceInOrderThenFinishesOnce) {
  Simulation sim = test::make_simulation(small_scene(6));
  std::vector<std::string> log;
  Recorder a("a", log), b("b", log);
  RunLoop loop{&a, &b};
  const RunOutcome end = loop.run(sim);
  EXPECT_EQ(end.end, RunEnd::finished);
  EXPECT_EQ(end.steps_done, 6);
  EXPECT_TRUE(end.reason.empty());
  const std::vector<std::string> want = {"start 0", "step 1", "step 2", "step 3",
                                         "step 4", "step 5", "step 6", "finish"};
  EXPECT_EQ(events_of(log, "a"), want);
  EXPECT_EQ(events_of(log, "b"), want);
  // Steps reach the observers in the order added; the ends come in the reverse order.
  ASSERT_GE(log.size(), 4u);
  EXPECT_EQ(log[2], "a:step 1");
  EXPECT_EQ(log[3], "b:step 1");
  EXPECT_EQ(log[log.size() - 2], "b:finish");
  EXPECT_EQ(log.back(), "a:finish");
  EXPECT_TRUE(a.ends.empty() && b.ends.empty()) << "no on_failure for a finished run";
}

TEST(RunLoop, AStepCountRunsExactlyThatManyStepsPastTheScenesEnd) {
  Simulation sim = test::make_simulation(small_scene(2));
  std::vector<std::string> log;
  Recorder a("a", log);
  RunLoopOptions options;
  options.steps = 4;
  EXPECT_EQ(RunLoop{&a}.run(sim, options).end, RunEnd::finished);
  EXPECT_EQ(events_of(log, "a"), (std::vector<std::string>{"start 0", "step 1", "step 2", "step 3", "step 4", "finish"}));
  options.steps = 0;
  log.clear();
  EXPECT_EQ(RunLoop{&a}.run(sim, options).steps_done, 4);
  EXPECT_EQ(events_of(log, "a"), (std::vector<std::string>{"start 4", "finish"}));
}

TEST(RunLoop, AThrowingObserverReachesEveryOnFailureAndLeavesMetricsPartial) {
  TempDir t;
  Simulation sim = test::make_simulation(small_scene(10));
  std::vector<std::string> log;
  MetricsObserver metrics(t / "metrics.csv");
  Recorder a("a", log), b("b", log);
  b.throw_at_step = 3;
  RunLoop loop{&metrics, &a, &b};
  try {
    loop.run(sim);
    FAIL() << "the observer's exception should come through";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "b cannot go on");
  }
  EXPECT_EQ(events_of(log, "a"), (std::vector<std::string>{"start 0", "step 1", "step 2", "step 3",
                                                          "failure b cannot go on"}));
  EXPECT_EQ(events_of(log, "b").back(), "failure b cannot go on") << "the thrower gets on_failure too";
  EXPECT_EQ(a.ends, std::vector<RunEnd>{RunEnd::error});
  EXPECT_FALSE(fs::exists(t / "metrics.csv"));
  ASSERT_TRUE(fs::exists(t / "metrics.csv.partial"));
  EXPECT_EQ(lines_in(t / "metrics.csv.partial"), 1 + 3) << "the header and the three steps done";
  EXPECT_EQ(metrics.writer().abandon_reason(), "b cannot go on");
}

TEST(RunLoop, AFailedStepEndsTheRunThroughOnFailure) {
  TempDir t;
  Simulation sim = test::make_simulation(escaping_scene());
  std::vector<std::string> log;
  MetricsObserver metrics(t / "metrics.csv");
  Recorder a("a", log);
  RunLoop loop{&metrics, &a};
  const RunOutcome end = loop.run(sim);
  EXPECT_EQ(end.end, RunEnd::simulation_failed);
  EXPECT_NE(end.reason.find("particle"), std::string::npos) << end.reason;
  EXPECT_EQ(a.ends, std::vector<RunEnd>{RunEnd::simulation_failed});
  for (const std::string& e : events_of(log, "a")) EXPECT_NE(e, "finish");
  EXPECT_FALSE(fs::exists(t / "metrics.csv"));
  EXPECT_TRUE(fs::exists(t / "metrics.csv.partial"));
}

TEST(RunLoop, CtrlCStopsBeforeTheNextStepAndTheHandlerComesBack) {
  TempDir t;
  Simulation sim = test::make_simulation(small_scene(10));
  std::vector<std::string> log;
  MetricsObserver metrics(t / "metrics.csv");
  Recorder a("a", log);
  a.interrupt_at_step = 2;
  const auto before = std::signal(SIGINT, ignore_signal);
  RunLoopOptions options;
  options.stop_on_interrupt = true;
  const RunOutcome end = RunLoop{&metrics, &a}.run(sim, options);
  const auto after = std::signal(SIGINT, before);
  EXPECT_EQ(after, &ignore_signal) << "the loop gives SIGINT back to the handler it found";
  EXPECT_EQ(end.end, RunEnd::interrupted);
  EXPECT_EQ(end.steps_done, 2);
  EXPECT_EQ(events_of(log, "a"), (std::vector<std::string>{"start 0", "step 1", "step 2", "failure interrupted"}));
  EXPECT_TRUE(fs::exists(t / "metrics.csv.partial"));
  EXPECT_EQ(lines_in(t / "metrics.csv.partial"), 1 + 2);
}

TEST(RunLoop, AThrowingOnFinishFailsTheObserversNotYetFinished) {
  TempDir t;
  Simulation sim = test::make_simulation(small_scene(3));
  std::vector<std::string> log;
  MetricsObserver metrics(t / "metrics.csv");
  Recorder a("a", log), b("b", log), c("c", log);
  b.throw_on_finish = true;
  RunLoop loop{&metrics, &a, &b, &c};
  EXPECT_THROW(loop.run(sim), std::runtime_error);
  // c finished (closed first), b threw while finishing, a and metrics never finished.
  EXPECT_EQ(events_of(log, "c").back(), "finish");
  EXPECT_TRUE(c.ends.empty());
  EXPECT_EQ(events_of(log, "b").back(), "failure b cannot finish");
  EXPECT_EQ(events_of(log, "a").back(), "failure b cannot finish");
  EXPECT_FALSE(fs::exists(t / "metrics.csv"));
  EXPECT_TRUE(fs::exists(t / "metrics.csv.partial"));
}

TEST(RunLoop, TotalsSumTheSteps) {
  Simulation sim = test::make_simulation(small_scene(4));
  TotalsObserver totals;
  long density = 0;
  struct Sum : RunObserver {
    long& density;
    explicit Sum(long& d) : density(d) {}
    void on_step(Simulation&, const StepReport& r) override { density += r.density_iterations; }
  } sum(density);
  RunLoop{&totals, &sum}.run(sim);
  EXPECT_EQ(totals.totals().steps, 4);
  EXPECT_EQ(totals.totals().density_iterations, density);
  EXPECT_DOUBLE_EQ(totals.totals().mean_density_iterations(), density / 4.0);
}

// --- through the program ---------------------------------------------------------------------

namespace {

// The dam break of small_scene() as a scene file, every setting not named at its default.
std::string tiny_scene_json(const std::string& velocity, bool clamp) {
  return std::string(R"({"name": "tiny", "particle_radius": 0.025,)") +
         (clamp ? "" : R"( "boundary": {"clamp": false},)") +
         R"( "container": {"min": [0, 0, 0], "max": [0.6, 0.3, 0.4]},
  "fluid_blocks": [{"min": [0, 0, 0], "max": [0.25, 0.3, 0.3], "velocity": )" + velocity + R"(}],
  "time": {"mode": "fixed", "dt": 0.005, "steps": 6}})";
}

// A build with the renderer on a machine where it cannot start refuses frames (exit 2).
bool renderer_refused(const test::CommandResult& r) {
  return r.output.find("cannot render frames") != std::string::npos;
}

}  // namespace

TEST(RunLoopCli, AFailedRunWithFramesKeepsPartialTimingsAndNoRunJson) {
  TempDir t;
  std::ofstream(t / "fast.json") << tiny_scene_json("[300, 0, 0]", false);
  const auto r = test::run_dfpbf("run " + t / "fast.json" + " --backend cpu --quiet --width 64 --height 48 --out " +
                                 t / "out");
  if (renderer_refused(r)) GTEST_SKIP() << "no renderer: " << r.output;
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("no run.json written"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(t / "out/run.json"));
  EXPECT_FALSE(fs::exists(t / "out/metrics.csv"));
  EXPECT_TRUE(fs::exists(t / "out/metrics.csv.partial"));
  EXPECT_FALSE(fs::exists(t / "out/frames.csv"));
#if defined(DFPBF_HAVE_RENDER)
  EXPECT_TRUE(fs::exists(t / "out/frames.csv.partial")) << r.output;
  EXPECT_TRUE(fs::exists(t / "out/frames/frame_00000.png")) << "the frame of the initial state is kept";
#else
  EXPECT_NE(r.output.find("no renderer"), std::string::npos) << r.output;
#endif
}

TEST(RunLoopCli, AFinishedRunRenamesEverythingAndWritesRunJson) {
  TempDir t;
  std::ofstream(t / "tiny.json") << tiny_scene_json("[0, 0, 0]", true);
  const auto r = test::run_dfpbf("run " + t / "tiny.json" + " --backend cpu --quiet --width 64 --height 48 --fps 200 "
                                 "--vtk-every 3 --out " + t / "out");
  if (renderer_refused(r)) GTEST_SKIP() << "no renderer: " << r.output;
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(t / "out/run.json"));
  EXPECT_FALSE(fs::exists(t / "out/metrics.csv.partial"));
  EXPECT_EQ(lines_in(t / "out/metrics.csv"), 1 + 6);
  for (const char* f : {"vtk/particles_000000.vtk", "vtk/particles_000003.vtk", "vtk/particles_000006.vtk"})
    EXPECT_TRUE(fs::exists(t / ("out/" + std::string(f)))) << f;
  const std::string json = test::read_file(t / "out/run.json");
  EXPECT_NE(json.find("\"steps\": 6"), std::string::npos) << json;
#if defined(DFPBF_HAVE_RENDER)
  EXPECT_FALSE(fs::exists(t / "out/frames.csv.partial"));
  // 6 steps of 5 ms at 200 frames a second: frames 0 to 6.
  EXPECT_EQ(lines_in(t / "out/frames.csv"), 1 + 7);
  EXPECT_NE(json.find("\"frames\": 7"), std::string::npos) << json;
#endif
}
