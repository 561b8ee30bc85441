// The frames of `dfpbf run` and the timed frame path of `dfpbf bench --render`: what exists of
// them with the renderer (frame_output.h) and without it. This is the one place that asks
// whether the build has the renderer (DFPBF_HAVE_RENDER).
#pragma once

#include "app/commands.h"
#include "app/run_loop.h"
#include "io/frame_timings.h"
#include "io/output_dir.h"

#include <memory>
#include <stdexcept>
#include <string>

namespace dfpbf::app {

// The renderer could not start; what() says what is missing.
class FramesUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a run's frames came to (zeros and empty strings for a run without frames).
struct FrameRunSummary {
  long frames = 0;      // frames started
  long written = 0;     // PNGs written
  double fps = 0.0;     // frames a simulated second
  std::string sharing;  // how the particles reached the GL buffer
  std::string style;    // "particles" or "water"; empty without frames
  long diffuse_most = -1;  // the most spray, foam and bubble particles at once; -1: the frames have none
  long diffuse_cap = 0;
  FrameTimingSummary timings;
};

// The frames of a run as an observer: frame k at t = k / fps, rendered after the step that
// reaches it; on_finish writes every frame started and DIR/frames.csv, on_failure the frames
// started and DIR/frames.csv.partial.
class FrameObserver : public RunObserver {
 public:
  // Creates DIR/frames; call once the output folder exists, before the run.
  virtual void open(const OutputDir& out) = 0;
  // The run header's "frames: ..." line (with the renderer's lines after it, where it has one).
  virtual std::string note() const = 0;
  // Complete after on_finish.
  virtual FrameRunSummary summary() const = 0;
};

// The frames `o` asks for. With --no-frames, an observer that writes none; in a build without
// the renderer, the same after a warning on stderr. Otherwise it starts the renderer, and
// throws FramesUnavailable when it cannot.
std::unique_ptr<FrameObserver> make_frame_observer(const RunOptions& o, const PreparedRun& prepared);

// Removes DIR/frame_*.png (and frame_*.png.partial) of an earlier run, so that a shorter rerun
// cannot leave frames that look like its own.
void remove_stale_frames(const std::string& frames_dir);

// `dfpbf bench --render`: the whole frame path timed on one state (the last after the timed
// steps, or the initial one with --render-only): particles into the GL buffer, draw, read-back,
// PNG on the workers, through the same FrameOutput as `dfpbf run`.
struct FramePathTiming {
  FrameTimingSummary medians;  // over the timed frames (the warm-up frames left out)
  double wall_ms_per_frame = 0;  // the whole path, pipelined, from the first timed frame to the last PNG written
  double frames_per_s = 0;
  std::string renderer, device_note, sharing, frames_dir;
};

// Throws FramesUnavailable when the renderer cannot start, and std::runtime_error in a build
// without the renderer.
FramePathTiming time_frame_path(const BenchOptions& o, PreparedRun& prepared);

}  // namespace dfpbf::app
