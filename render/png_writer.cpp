#include "render/png_writer.h"
#include "render/render_error.h"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb_image_write.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace dfpbf::render {

namespace {

// stb's defaults try all five PNG filters on every row and compress at level 8; one filter (Sub)
// at level 4 encoded a 1920x1080 frame in 97 ms instead of 235 ms, 3 % larger (2-core
// development machine, bench/RESULTS.md). stb keeps these settings in globals: they are set
// once, before any worker encodes (a function-local static is initialised exactly once).
void configure_stb_once() {
  static const bool configured = [] {
    stbi_write_force_png_filter = 1;
    stbi_write_png_compression_level = 4;
    return true;
  }();
  (void)configured;
}

}  // namespace

void write_png_rgba(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba,
                    bool bottom_up) {
  configure_stb_once();
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  if (width <= 0 || height <= 0 || rgba.size() != row * static_cast<std::size_t>(height))
    throw RenderError("write_png_rgba: " + path + ": pixel buffer does not match " + std::to_string(width) + "x" +
                      std::to_string(height));
  // RGB, top row first (the alpha channel of a frame is always opaque).
  std::vector<uint8_t> rgb(static_cast<std::size_t>(width) * height * 3);
  for (int y = 0; y < height; ++y) {
    const uint8_t* src = rgba.data() + row * static_cast<std::size_t>(bottom_up ? height - 1 - y : y);
    uint8_t* dst = rgb.data() + static_cast<std::size_t>(width) * 3 * y;
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) dst[3 * x + c] = src[4 * x + c];
  }
  const std::string partial = path + ".partial";
  if (!stbi_write_png(partial.c_str(), width, height, 3, rgb.data(), width * 3)) {
    std::remove(partial.c_str());
    throw RenderError("cannot write " + partial);
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(partial.c_str());
    throw RenderError("cannot rename " + partial + " to " + path + ": " + why);
  }
}

}  // namespace dfpbf::render
