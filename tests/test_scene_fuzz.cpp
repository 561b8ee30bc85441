// Fuzzed scenes through the dfpbf program: every key of the schema set in turn to extreme and
// wrong values, and random bytes of a valid file changed, each run as `dfpbf run` in a child
// process with a wall-clock limit. Whatever the input, the program must end with 0 (ran), 2 (bad
// input, with a message naming the file, and nothing written) or 3 (the simulation failed, with
// a message): never a signal, a hang or the text of an uncaught exception.
//
// Each case is also loaded in this process with the same overrides, so that a refusal the loader
// makes is known beforehand: the program must then exit 2 with the loader's first line.
//
// To rerun one failing case: DFPBF_FUZZ_CASE=N (and DFPBF_FUZZ_SEED=S where the failure names
// another seed) with --gtest_filter=SceneFuzz.*; the failing scene is also written to the
// temporary folder as dfpbf_fuzz_failure_<test>_<case>.json.
#include "process_test_support.h"
#include "scene/scene_loader.h"
#include "scene/scene_size.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

namespace fs = std::filesystem;

namespace {

using json = nlohmann::json;
using dfpbf::test::ChildResult;
using dfpbf::test::TempDir;

constexpr double kTimeoutSeconds = 20.0;
constexpr std::uint32_t kDefaultSeed = 20240611;

// Runs longer than this many steps, valid but slow, get --steps 3: the test looks for crashes,
// not for how long a legal run takes. Past the loader's own bound (1e9) they run as they are,
// since that refusal is part of what is tested.
constexpr double kLongRunSteps = 300.0;
constexpr double kLoaderStepBound = 1e9;
// Scenes estimated above this many fluid particles run one step only.
constexpr double kLargeScene = 30000.0;

std::uint32_t seed() {
  const char* s = std::getenv("DFPBF_FUZZ_SEED");
  return s ? static_cast<std::uint32_t>(std::strtoul(s, nullptr, 10)) : kDefaultSeed;
}

std::optional<int> only_case() {
  const char* s = std::getenv("DFPBF_FUZZ_CASE");
  if (!s) return std::nullopt;
  return std::atoi(s);
}

// The resting column (245 particles) with a short duration, so that runs without --steps end
// after three steps, and with a wind and a render section, so that their keys are read too.
json base_scene() {
  std::ifstream in(DFPBF_SOURCE_DIR "/scenes/resting_column.json");
  json j = json::parse(in);
  j["time"]["duration"] = 0.015;
  j["wind"] = json::parse(R"({
    "enabled": true, "velocity": [-2, 0, 0], "amplitude": 1.0, "beta": 1.5, "seed": 1,
    "noise_redraw": "step", "noise_scale": 1.0, "air_density": 1.293, "reference_height": 10,
    "roughness_length": 0.01, "bottom": 0, "pulse": {"period": 1, "width": 0.5},
    "acts_on": "all", "surface_density_ratio": 0.9})");
  j["render"] = json::parse(R"({
    "camera": {"position": [2, -2, 1], "look_at": [0.2, 0.2, 0.3], "up": [0, 0, 1], "fov": 40},
    "fps": 30, "speed_min": 0, "speed_max": 2, "show_boundary": false})");
  return j;
}

// Keys the base scene leaves out (optional, or exclusive with a key it has): set in turn too.
const char* const kAbsentKeys[] = {"/solver/warm_start",      "/solver/warm_start_cap", "/solver/max_correction",
                                   "/solver/max_density_error", "/time/max_courant",      "/time/max_substeps",
                                   "/wind/pulse/a3_period",     "/wind/pulse/a3_pulse_width"};

// Every key of the base scene, sections included, as JSON pointers.
void collect_keys(const json& j, const std::string& pointer, std::vector<std::string>& out) {
  if (!pointer.empty()) out.push_back(pointer);
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) collect_keys(it.value(), pointer + "/" + it.key(), out);
  } else if (j.is_array() && !j.empty() && j[0].is_object()) {
    for (std::size_t i = 0; i < j.size(); ++i) collect_keys(j[i], pointer + "/" + std::to_string(i), out);
  }
}

// "/fluid_blocks/0/min" -> "fluid_blocks[0].min", the form the loader's messages use.
std::string message_key(const std::string& pointer) {
  std::string out, part;
  std::istringstream in(pointer.substr(1));
  while (std::getline(in, part, '/')) {
    const bool index = !part.empty() && part.find_first_not_of("0123456789") == std::string::npos;
    out += index ? "[" + part + "]" : (out.empty() ? "" : ".") + part;
  }
  return out;
}

// Values written as JSON text, so that literals a json object cannot hold (1e999, bare NaN)
// reach the loader as a file would have them. The six numeric extremes go to every key; the
// others rotate over the keys, so that each is tried on several.
const std::vector<std::string>& numeric_extremes() {
  static const std::vector<std::string> v = {"0", "-1", "1e-300", "1e300", "1e308", "-1e308"};
  return v;
}
const std::vector<std::string>& wrong_values() {
  static const std::vector<std::string> v = {
      "\"NaN\"", "\"inf\"", "\"-Infinity\"", "NaN", "1e999", "-1e999", "9223372036854775807",
      "18446744073709551615", "123456789012345678901234567890", "2147483647", "-2147483649", "[]", "{}",
      "true", "null", "\"" + std::string(10000, 'x') + "\"", "[1e308, 1e308, 1e308]", "[-1e308, -1e308, 1e308]",
      "[0, 0]", "[1, 2, 3, 4]", "[\"a\", \"b\", \"c\"]", "\"\"", "0.5", "[[]]", "{\"min\": 1}"};
  return v;
}
constexpr int kWrongValuesPerKey = 5;

// The JSON kind of a value, to tell a value of the wrong kind, which the loader must refuse.
std::string kind(const json& v) {
  if (v.is_number()) return "number";
  if (v.is_string()) return "string";
  if (v.is_boolean()) return "boolean";
  if (v.is_array()) return "array";
  if (v.is_object()) return "object";
  return "null";
}

// Keys that take a number or a word ("default", "calibrated", "time", "auto"): any kind may be fine.
bool takes_several_kinds(const std::string& key) {
  return key == "solver.omega" || key == "solver.epsilon" || key == "boundary.volume_scale" || key == "wind.seed" ||
         key == "render.speed_max";
}

std::string with_value(const json& base, const std::string& pointer, const std::string& raw) {
  json j = base;
  const std::string marker = "@@fuzz-value@@";
  j[json::json_pointer(pointer)] = marker;
  std::string text = j.dump(2);
  const std::string quoted = "\"" + marker + "\"";
  text.replace(text.find(quoted), quoted.size(), raw);
  return text;
}

// The steps the scene would run (time.steps, else duration over dt, or over dt_min in cfl mode).
double planned_steps(const dfpbf::Scene& s) {
  if (s.time.steps > 0) return s.time.steps;
  const double step = s.time.mode == dfpbf::TimeStepMode::cfl ? s.time.dt_min : s.time.dt;
  return std::ceil(s.time.duration / step - 1e-9);
}

struct Loaded {
  std::optional<dfpbf::Scene> scene;
  std::string refusal;      // the SceneError's text
  std::string other_error;  // any other exception: a bug of the loader
};

Loaded load(const std::string& text, const std::string& origin, const std::vector<dfpbf::SceneOverride>& overrides) {
  Loaded l;
  try {
    l.scene = dfpbf::parse_scene(text, origin, overrides);
  } catch (const dfpbf::SceneError& e) {
    l.refusal = e.what();
  } catch (const std::exception& e) {
    l.other_error = std::string("uncaught ") + typeid(e).name() + ": " + e.what();
  }
  return l;
}

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

bool has_line_starting_with(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) return true;
  return false;
}

std::string tail(const std::string& s, std::size_t n = 1500) { return s.size() > n ? "..." + s.substr(s.size() - n) : s; }

// One fuzzed scene: the text, where it came from (for the failure message), whether it runs
// without --steps when its length allows, and the key changed, when one was.
struct Case {
  int index;
  std::string text;
  std::string what;
  bool without_steps;
  std::string key;               // message form; empty for byte mutations
  std::optional<std::string> expect_refusal_naming;  // the key a refusal must name
};

class FuzzRunner {
 public:
  explicit FuzzRunner(std::string test) : test_(std::move(test)) {}

  void run(const Case& c) {
    const std::string scene_path = dir_ / ("case_" + std::to_string(c.index) + ".json");
    const std::string out_dir = dir_ / ("out_" + std::to_string(c.index));
    std::ofstream(scene_path, std::ios::binary) << c.text;

    // How the program is called: the case's choice, unless the scene is valid and long or large.
    std::vector<std::string> args = {DFPBF_BINARY, "run", scene_path, "--out", out_dir, "--no-frames", "--quiet",
                                     "--backend", "cpu"};
    std::vector<dfpbf::SceneOverride> overrides;
    const Loaded plain = load(c.text, scene_path, {});
    std::string steps;
    if (!c.without_steps) steps = "3";
    if (plain.scene) {
      const double planned = planned_steps(*plain.scene);
      if (dfpbf::estimate_scene_size(*plain.scene).fluid_particles > kLargeScene) steps = "1";
      else if (steps.empty() && planned > kLongRunSteps && planned <= kLoaderStepBound) steps = "3";
    }
    if (!steps.empty()) {
      args.insert(args.end(), {"--steps", steps});
      overrides.push_back({"time.steps", steps});
    }
    const Loaded expected = overrides.empty() ? plain : load(c.text, scene_path, overrides);

    const ChildResult r = dfpbf::test::run_child(args, kTimeoutSeconds, {"OMP_NUM_THREADS=1"});
    ++runs_;
    codes_[r.exit_code == 0 ? 0 : r.exit_code == 2 ? 1 : r.exit_code == 3 ? 2 : 3]++;

    std::vector<std::string> problems;
    if (!expected.other_error.empty()) problems.push_back("the loader threw " + expected.other_error);
    if (r.timed_out) {
      problems.push_back("hang: no exit within " + std::to_string(kTimeoutSeconds) + " s");
    } else if (r.signal != 0) {
      problems.push_back("killed by signal " + std::to_string(r.signal) + " (" + strsignal(r.signal) + ")");
    } else if (r.exit_code != 0 && r.exit_code != 2 && r.exit_code != 3) {
      problems.push_back("exit code " + std::to_string(r.exit_code) + ", expected 0, 2 or 3");
    }
    for (const char* raw : {"terminate called", "what():", "Segmentation", "Aborted", "std::", "bad_alloc",
                            "vector::", "basic_string", "[json.exception"}) {
      if (r.err.find(raw) != std::string::npos || r.out.find(raw) != std::string::npos)
        problems.push_back(std::string("the output holds raw exception text '") + raw + "'");
    }
    if (r.exit_code != 0 && !r.timed_out && !has_line_starting_with(r.err, "dfpbf"))
      problems.push_back("a non-zero exit without a message starting with 'dfpbf' on stderr");

    const bool metrics = fs::exists(out_dir + "/metrics.csv"), partial = fs::exists(out_dir + "/metrics.csv.partial"),
               summary = fs::exists(out_dir + "/run.json");
    if (r.exit_code == 2) {
      if (r.err.find(scene_path) == std::string::npos) problems.push_back("the refusal does not name the scene file");
      if (metrics || partial || summary) problems.push_back("a refused scene left metrics.csv(.partial) or run.json");
    }
    if (r.exit_code == 3 && (metrics || summary)) problems.push_back("a failed run left metrics.csv or run.json");
    if (r.exit_code == 0 && !(metrics && summary)) problems.push_back("a finished run has no metrics.csv or run.json");

    if (!expected.scene && expected.other_error.empty()) {
      if (r.exit_code != 2) problems.push_back("the loader refuses this scene, but the program exited " +
                                               std::to_string(r.exit_code));
      else if (r.err.find(first_line(expected.refusal)) == std::string::npos)
        problems.push_back("the program's message is not the loader's: " + first_line(expected.refusal));
    }
    if (c.expect_refusal_naming) {
      if (expected.scene) {
        problems.push_back("a value of the wrong kind for '" + *c.expect_refusal_naming + "' was accepted");
      } else if (expected.refusal.find("'" + *c.expect_refusal_naming) == std::string::npos) {
        problems.push_back("the refusal does not name '" + *c.expect_refusal_naming + "': " +
                           first_line(expected.refusal));
      }
    }

    if (!problems.empty()) report(c, args, problems, r);
    fs::remove_all(out_dir);
  }

  // A case that went wrong: keep its scene, and say how to run it again.
  void report(const Case& c, const std::vector<std::string>& args, const std::vector<std::string>& problems,
              const ChildResult& r) const {
    const std::string keep =
        (fs::temp_directory_path() / ("dfpbf_fuzz_failure_" + test_ + "_" + std::to_string(c.index) + ".json"))
            .string();
    std::ofstream(keep, std::ios::binary) << c.text;
    std::string command;
    for (const std::string& a : args) command += (command.empty() ? "" : " ") + a;
    std::string all;
    for (const std::string& p : problems) all += "\n  - " + p;
    ADD_FAILURE() << "seed " << seed() << ", case " << c.index << " (" << c.what << "):" << all
                  << "\n  scene kept as " << keep << "\n  command: " << command << "\n  exit " << r.exit_code
                  << ", signal " << r.signal << "\n  stderr: " << tail(r.err)
                  << "\n  rerun: DFPBF_FUZZ_SEED=" << seed() << " DFPBF_FUZZ_CASE=" << c.index
                  << " dfpbf_tests --gtest_filter=SceneFuzz." << test_;
  }

  ~FuzzRunner() {
    std::printf("[ fuzz     ] %s, seed %u: %d cases: %d ran, %d refused (exit 2), %d failed (exit 3), %d other\n",
                test_.c_str(), seed(), runs_, codes_[0], codes_[1], codes_[2], codes_[3]);
  }

  int runs() const { return runs_; }
  // Runs that ended 0, 2, 3 and otherwise: both refusals and runs must occur, or the fuzzing
  // tests nothing but the parser.
  int count(int slot) const { return codes_[slot]; }

 private:
  std::string test_;
  TempDir dir_{"dfpbf_fuzz"};
  int runs_ = 0;
  int codes_[4] = {0, 0, 0, 0};
};

// The runner itself: a hang, a crash and an exit code are told apart.
TEST(SceneFuzz, TheChildRunnerSeesHangsSignalsAndExitCodes) {
  const ChildResult hang = dfpbf::test::run_child({"/bin/sh", "-c", "sleep 10"}, 0.5);
  EXPECT_TRUE(hang.timed_out);
  EXPECT_EQ(hang.signal, SIGKILL);
  const ChildResult crash = dfpbf::test::run_child({"/bin/sh", "-c", "kill -SEGV $$"}, 5.0);
  EXPECT_FALSE(crash.timed_out);
  EXPECT_EQ(crash.signal, SIGSEGV);
  const ChildResult refusal = dfpbf::test::run_child({"/bin/sh", "-c", "echo out; echo \"dfpbf: $X\" >&2; exit 2"}, 5.0,
                                                     {"X=no"});
  EXPECT_EQ(refusal.exit_code, 2);
  EXPECT_EQ(refusal.signal, 0);
  EXPECT_EQ(refusal.out, "out\n");
  EXPECT_EQ(refusal.err, "dfpbf: no\n");
}

TEST(SceneFuzz, BaseSceneRuns) {
  // The cases below change one thing of this scene; it must run as it is.
  FuzzRunner runner("BaseSceneRuns");
  runner.run(Case{0, base_scene().dump(2), "the base scene", true, "", std::nullopt});
  EXPECT_EQ(runner.count(0), 1);
}

TEST(SceneFuzz, EveryKeyExtremeAndWrongValues) {
  const json base = base_scene();
  std::vector<std::string> keys;
  collect_keys(base, "", keys);
  for (const char* k : kAbsentKeys) keys.emplace_back(k);

  FuzzRunner runner("EveryKeyExtremeAndWrongValues");
  const std::optional<int> only = only_case();
  const auto& wrong = wrong_values();
  int index = 0;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const std::string& pointer = keys[k];
    const std::string key = message_key(pointer);
    const json::json_pointer jp(pointer);
    const std::optional<std::string> base_kind =
        base.contains(jp) ? std::optional<std::string>(kind(base.at(jp))) : std::nullopt;
    std::vector<std::string> values = numeric_extremes();
    for (int j = 0; j < kWrongValuesPerKey; ++j)
      values.push_back(wrong[(k * kWrongValuesPerKey + static_cast<std::size_t>(j)) % wrong.size()]);
    for (const std::string& raw : values) {
      const int i = index++;
      if (only && *only != i) continue;
      Case c{i, with_value(base, pointer, raw), "key " + key + " = " + raw.substr(0, 40),
             // Time keys matter only where the scene's own duration decides the run's length.
             pointer.rfind("/time", 0) == 0 || i % 4 == 0, key, std::nullopt};
      const json parsed = json::parse(c.text, nullptr, false);
      if (!parsed.is_discarded() && base_kind && !takes_several_kinds(key) &&
          kind(parsed.at(jp)) != *base_kind)
        c.expect_refusal_naming = key;
      runner.run(c);
    }
  }
  if (!only) {
    EXPECT_GT(runner.runs(), 300);
    EXPECT_GT(runner.count(0), 20) << "too few fuzzed scenes ran: the values tested only the parser";
    EXPECT_GT(runner.count(1), 200);
  }
}

TEST(SceneFuzz, MutatedBytes) {
  const std::string text = base_scene().dump(2);
  // Bytes that make JSON and numbers change meaning, and now and then any byte at all.
  const std::string interesting = std::string("0123456789-+eE.\":,[]{}ntfa \\") + '\0' + "\xff";
  constexpr int kCases = 250;
  std::mt19937 rng(seed());
  // mt19937's output is fixed by the standard (distributions are not), so a seed names the
  // same cases everywhere.
  const auto below = [&rng](std::size_t n) { return static_cast<std::size_t>(rng() % n); };

  FuzzRunner runner("MutatedBytes");
  const std::optional<int> only = only_case();
  // Half the edits land on a digit of a number, so that many mutated files stay JSON and reach
  // the value checks and the run, not only the parser.
  const std::string digits_of_numbers = "0123456789-.eE";
  std::vector<std::size_t> number_bytes;
  for (std::size_t k = 0; k < text.size(); ++k)
    if (std::isdigit(static_cast<unsigned char>(text[k]))) number_bytes.push_back(k);
  for (int i = 0; i < kCases; ++i) {
    std::string t = text;
    std::string what;
    const std::size_t edits = 1 + below(4);
    for (std::size_t e = 0; e < edits; ++e) {
      const bool on_number = below(2) == 0;
      std::size_t at = on_number ? number_bytes[below(number_bytes.size())] : below(t.size());
      if (at >= t.size()) at = t.size() - 1;  // earlier deletions shortened the text
      const std::size_t op = below(10);
      const char byte = on_number ? digits_of_numbers[below(digits_of_numbers.size())]
                        : below(10) < 7 ? interesting[below(interesting.size())]
                                        : static_cast<char>(below(256));
      char note[64];
      if (op < 6) {
        std::snprintf(note, sizeof note, "%sbyte %zu -> 0x%02x", what.empty() ? "" : ", ", at,
                      static_cast<unsigned char>(byte));
        t[at] = byte;
      } else if (op < 8) {
        std::snprintf(note, sizeof note, "%sinsert 0x%02x at %zu", what.empty() ? "" : ", ",
                      static_cast<unsigned char>(byte), at);
        t.insert(t.begin() + static_cast<std::ptrdiff_t>(at), byte);
      } else {
        std::snprintf(note, sizeof note, "%sdelete byte %zu", what.empty() ? "" : ", ", at);
        t.erase(at, 1);
      }
      what += note;
    }
    if (only && *only != i) continue;
    runner.run(Case{i, t, what, i % 4 == 0, "", std::nullopt});
  }
  if (!only) {
    EXPECT_EQ(runner.runs(), kCases);
    EXPECT_GT(runner.count(0), 10) << "too few mutated scenes ran: the mutations tested only the parser";
    EXPECT_GT(runner.count(1), 50) << "too few mutations were refused";
  }
}

}  // namespace
