// The CUDA backend's environment settings (host/engine/cuda_tuning.h), checked without a GPU.
#include "engine/cuda_tuning.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace dfpbf {
namespace {

std::string message_of(const char* lanes, const char* deterministic, const char* kernel_times = nullptr,
                       const char* row_scratch = nullptr) {
  try {
    cuda_tuning_from(lanes, deterministic, kernel_times, row_scratch);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CudaTuning, UnsetMeansTheDefaults) {
  for (const char* unset : {static_cast<const char*>(nullptr), ""}) {
    const CudaTuning t = cuda_tuning_from(unset, unset, unset);
    EXPECT_EQ(t.lanes, 4);
    EXPECT_TRUE(t.deterministic);
    EXPECT_FALSE(t.kernel_times);
  }
}

TEST(CudaTuning, EveryAllowedLaneCountIsTaken) {
  for (int l : {1, 2, 4, 8, 16}) EXPECT_EQ(cuda_tuning_from(std::to_string(l).c_str(), nullptr).lanes, l);
}

TEST(CudaTuning, DeterminismCanBeSwitchedOffAndOn) {
  EXPECT_FALSE(cuda_tuning_from(nullptr, "0").deterministic);
  EXPECT_TRUE(cuda_tuning_from(nullptr, "1").deterministic);
}

TEST(CudaTuning, KernelTimesCanBeSwitchedOnAndOff) {
  EXPECT_TRUE(cuda_tuning_from(nullptr, nullptr, "1").kernel_times);
  EXPECT_FALSE(cuda_tuning_from(nullptr, nullptr, "0").kernel_times);
  EXPECT_TRUE(cuda_tuning_from(nullptr, nullptr, "1").deterministic);  // the others untouched
}

TEST(CudaTuning, RowScratchIsOffUnlessAskedFor) {
  EXPECT_FALSE(cuda_tuning_from(nullptr, nullptr, nullptr, nullptr).row_scratch);
  EXPECT_TRUE(cuda_tuning_from(nullptr, nullptr, nullptr, "1").row_scratch);
  EXPECT_FALSE(cuda_tuning_from(nullptr, nullptr, nullptr, "0").row_scratch);
  EXPECT_EQ(cuda_tuning_from(nullptr, nullptr, nullptr, "1").lanes, 4);  // the others untouched
}

TEST(CudaTuning, BadValuesNameTheVariableTheChoicesAndTheValue) {
  for (const char* bad : {"3", "32", "0", "four", " 4", "4x"}) {
    const std::string m = message_of(bad, nullptr);
    EXPECT_NE(m.find("DFPBF_CUDA_LANES"), std::string::npos) << bad;
    EXPECT_NE(m.find("1, 2, 4, 8 or 16"), std::string::npos) << m;
    EXPECT_NE(m.find(std::string("'") + bad + "'"), std::string::npos) << m;
  }
  for (const char* bad : {"2", "yes", "off", "00"}) {
    const std::string m = message_of(nullptr, bad);
    EXPECT_NE(m.find("DFPBF_CUDA_DETERMINISTIC"), std::string::npos) << bad;
    EXPECT_NE(m.find(std::string("'") + bad + "'"), std::string::npos) << m;
  }
  for (const char* bad : {"2", "yes", "on", "01"}) {
    const std::string m = message_of(nullptr, nullptr, bad);
    EXPECT_NE(m.find("DFPBF_CUDA_KERNEL_TIMES"), std::string::npos) << bad;
    EXPECT_NE(m.find("expected 0"), std::string::npos) << m;
    EXPECT_NE(m.find(std::string("'") + bad + "'"), std::string::npos) << m;
  }
  for (const char* bad : {"2", "true", "1 "}) {
    const std::string m = message_of(nullptr, nullptr, nullptr, bad);
    EXPECT_NE(m.find("DFPBF_CUDA_ROW_SCRATCH"), std::string::npos) << bad;
    EXPECT_NE(m.find(std::string("'") + bad + "'"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace dfpbf
