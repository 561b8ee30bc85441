// tools/gpu-check.sh refuses what would make a device run do nothing: a stage it does not know,
// a repeat count that is not a whole number, and stages that need the CUDA build when there is
// none. Device time is scarce, so these must fail at once with a message, not after a summary.
// The script is copied into a fresh tree (it works from its own parent folder), so no build-gpu
// of this checkout can hide the missing-build case.
#include "process_test_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

namespace {

using dfpbf::test::CommandResult;
using dfpbf::test::run_shell;
using dfpbf::test::TempDir;

// A tree with only tools/gpu-check.sh in it; returns the command prefix that runs it there.
std::string script_in_fresh_tree(const TempDir& t) {
  namespace fs = std::filesystem;
  fs::create_directories(t / "tree/tools");
  fs::copy_file(DFPBF_SOURCE_DIR "/tools/gpu-check.sh", t / "tree/tools/gpu-check.sh");
  return "OUT=" + t / "out" + " bash " + t / "tree/tools/gpu-check.sh";
}

TEST(GpuCheckScript, AnUnknownStageStopsItBeforeAnyStage) {
  TempDir t;
  const CommandResult r = run_shell(script_in_fresh_tree(t) + " build scale10M");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown stage 'scale10M'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("scale10m"), std::string::npos) << "the message lists the stages: " << r.output;
  // Refused before the build stage ran, and no summary that looks like a finished run.
  EXPECT_EQ(r.output.find("summary"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(t / "out/configure.log"));
}

TEST(GpuCheckScript, TwoStagesInOneArgumentAreNotTakenForOne) {
  TempDir t;
  const CommandResult r = run_shell(script_in_fresh_tree(t) + " 'scale scale10m'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown stage 'scale scale10m'"), std::string::npos) << r.output;
}

// Every stage the usage comment at the top of the script names is one the script accepts (it gets
// as far as the missing-build refusal, or for the stages that build, the failed build of an empty
// tree), so the documented list and the checked one agree.
TEST(GpuCheckScript, EveryDocumentedStageIsAccepted) {
  const std::string text = dfpbf::test::read_file(DFPBF_SOURCE_DIR "/tools/gpu-check.sh");
  const std::string marker = "stages: ";
  const auto a = text.find(marker);
  ASSERT_NE(a, std::string::npos) << "no 'stages: ' in the usage comment";
  std::istringstream names(text.substr(a + marker.size(), text.find('\n', a) - a - marker.size()));
  int count = 0;
  for (std::string stage; names >> stage; ++count) {
    TempDir t;
    const CommandResult r = run_shell(script_in_fresh_tree(t) + " " + stage);
    EXPECT_EQ(r.output.find("unknown stage"), std::string::npos) << stage << ": " << r.output;
    if (stage == "build" || stage == "render") {
      // These two build first; in a tree with no sources the build fails, and says so.
      EXPECT_EQ(r.code, 1) << stage << ": " << r.output;
      EXPECT_NE(r.output.find("build: FAILED"), std::string::npos) << stage << ": " << r.output;
    } else {
      EXPECT_EQ(r.code, 2) << stage << ": " << r.output;
      EXPECT_NE(r.output.find("is missing"), std::string::npos) << stage << ": " << r.output;
    }
  }
  EXPECT_GE(count, 10) << "the usage comment's stage list was not read";
}

TEST(GpuCheckScript, ARepeatCountThatIsNotAWholeNumberIsRefused) {
  TempDir t;
  for (const char* bad : {"0", "2.5", "five"}) {
    const CommandResult r = run_shell("GPU_TEST_REPEAT=" + std::string(bad) + " " + script_in_fresh_tree(t) + " gputest");
    EXPECT_EQ(r.code, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("GPU_TEST_REPEAT"), std::string::npos) << r.output;
    std::filesystem::remove_all(t / "tree");
  }
}

TEST(GpuCheckScript, StagesThatNeedTheBuildStopWhenThereIsNone) {
  TempDir t;
  const CommandResult r = run_shell(script_in_fresh_tree(t) + " gputest video");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("build-gpu/dfpbf is missing"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("tools/gpu-check.sh build gputest video"), std::string::npos)
      << "the message gives the command with the build stage: " << r.output;
  EXPECT_EQ(r.output.find("summary"), std::string::npos) << r.output;
}

}  // namespace
