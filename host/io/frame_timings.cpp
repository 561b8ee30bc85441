#include "io/frame_timings.h"

#include "io/sample_statistics.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace dfpbf {

std::vector<std::string> frame_timing_columns() {
  return {"frame", "time", "step", "drawn", "sim_ms", "attributes_ms", "render_ms", "readback_ms", "encode_ms"};
}

void write_frame_timings(const std::string& path, const std::vector<FrameTiming>& rows) {
  const std::string partial = path + ".partial";
  std::FILE* f = std::fopen(partial.c_str(), "w");
  if (!f) throw std::runtime_error("frames: cannot open " + partial + ": " + std::strerror(errno));
  std::string text;
  for (const std::string& c : frame_timing_columns()) text += (text.empty() ? "" : ",") + c;
  text += '\n';
  char line[256];
  for (const FrameTiming& r : rows) {
    std::snprintf(line, sizeof line, "%ld,%.9g,%ld,%d,%.6g,%.6g,%.6g,%.6g,%.6g\n", r.frame, r.time, r.step,
                  r.drawn ? 1 : 0, r.sim_ms, r.attributes_ms, r.render_ms, r.readback_ms, r.encode_ms);
    text += line;
  }
  const bool ok = std::fputs(text.c_str(), f) >= 0 && std::fflush(f) == 0;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("frames: cannot write " + partial);
  if (std::rename(partial.c_str(), path.c_str()) != 0)
    throw std::runtime_error("frames: cannot rename " + partial + " to " + path + ": " + std::strerror(errno));
}

FrameTimingSummary summarise_frame_timings(const std::vector<FrameTiming>& rows) {
  FrameTimingSummary m;
  std::vector<double> sim, attributes, render, readback, encode;
  for (const FrameTiming& r : rows) {
    encode.push_back(r.encode_ms);
    if (!r.drawn) continue;
    sim.push_back(r.sim_ms);
    attributes.push_back(r.attributes_ms);
    render.push_back(r.render_ms);
    readback.push_back(r.readback_ms);
  }
  m.frames = static_cast<long>(rows.size());
  m.drawn = static_cast<long>(render.size());
  m.sim_ms = median(sim);
  m.attributes_ms = median(attributes);
  m.render_ms = median(render);
  m.readback_ms = median(readback);
  m.encode_ms = median(encode);
  m.mean_render_ms = mean(render);
  m.mean_readback_ms = mean(readback);
  m.mean_encode_ms = mean(encode);
  return m;
}

}  // namespace dfpbf
