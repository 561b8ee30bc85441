// frames.csv: the time each frame of a run cost, one row a frame, next to metrics.csv
// (README, "Output"). Written whole at the end of a run (frames.csv), or as frames.csv.partial
// when the run stopped early.
#pragma once

#include <string>
#include <vector>

namespace dfpbf {

struct FrameTiming {
  long frame = 0;            // k of frame_k.png
  double time = 0.0;         // the simulated time it shows, s
  long step = 0;             // the step whose state it shows
  // false for a frame that repeats the image of the frame before (a step that passed several
  // frame times): it costs only its own PNG, and its other times are 0.
  bool drawn = true;
  double sim_ms = 0.0;         // wall time of the steps since the frame before
  double attributes_ms = 0.0;  // particles into the vertex buffer (download + upload, or CUDA-GL sharing)
  double render_ms = 0.0;      // the draw on the GPU (GL timer query), or its wall time where not timed
  double readback_ms = 0.0;    // pixels into host memory (the pixel-buffer read and its map)
  double encode_ms = 0.0;      // PNG encoding and writing, on a worker thread
};

// The CSV columns, in order.
std::vector<std::string> frame_timing_columns();
// Writes PATH (through PATH.partial and a rename); throws std::runtime_error on failure.
void write_frame_timings(const std::string& path, const std::vector<FrameTiming>& rows);

// Medians (and means) over the drawn frames (encode: over every frame); 0 where there are none.
struct FrameTimingSummary {
  long frames = 0, drawn = 0;
  double sim_ms = 0, attributes_ms = 0, render_ms = 0, readback_ms = 0, encode_ms = 0;  // medians
  double mean_render_ms = 0, mean_readback_ms = 0, mean_encode_ms = 0;
};
FrameTimingSummary summarise_frame_timings(const std::vector<FrameTiming>& rows);

}  // namespace dfpbf
