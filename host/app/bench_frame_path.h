// dfpbf bench --render: the whole frame path timed on one state (the last after the timed
// steps, or the initial one with --render-only): particles into the GL buffer, draw, read-back,
// PNG on the workers, through the same FrameOutput as `dfpbf run`.
#pragma once

#include "app/commands.h"
#include "io/frame_timings.h"

#include <string>

namespace dfpbf::app {

struct FramePathTiming {
  FrameTimingSummary medians;  // over the timed frames (the warm-up frames left out)
  double wall_ms_per_frame = 0;  // the whole path, pipelined, from the first timed frame to the last PNG written
  double frames_per_s = 0;
  std::string renderer, device_note, sharing, frames_dir;
};

// Throws render::RenderError when the renderer cannot start; a build without the renderer
// throws std::runtime_error.
FramePathTiming time_frame_path(const BenchOptions& o, PreparedRun& prepared);

}  // namespace dfpbf::app
