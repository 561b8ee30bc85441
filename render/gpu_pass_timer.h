// The GPU time of a frame's passes, from GL_TIMESTAMP queries: one stamp where the frame starts
// and one after each pass, in two sets used on alternate frames, so that a set's results are
// read (waiting for them if need be) two frames after they were asked for. A diagnostic for the
// water style's speed (DFPBF_WATER_PASS_TIMES, docs/rendering.md): reading the stamps makes the
// CPU wait for the GPU now and then, so the frame path it measures runs a little slower.
#pragma once

#include <string>
#include <vector>

namespace dfpbf::render {

class GpuPassTimer {
 public:
  explicit GpuPassTimer(std::vector<std::string> pass_names);  // needs a current GL context
  ~GpuPassTimer();
  GpuPassTimer(const GpuPassTimer&) = delete;
  GpuPassTimer& operator=(const GpuPassTimer&) = delete;

  void begin_frame();
  void end_pass(std::size_t pass);  // passes in order, each once a frame; none outside one
  // "name median ms, ..., total median ms (N frames)"; collects what is pending.
  std::string summary();

 private:
  void collect(int set);
  std::vector<std::string> names_;
  std::vector<unsigned> queries_[2];
  bool pending_[2] = {false, false};
  bool in_frame_ = false;
  int set_ = 1;
  std::vector<std::vector<double>> ms_;  // by pass, one a collected frame
  std::vector<double> total_ms_;
};

}  // namespace dfpbf::render
