// The frame's overlay, drawn in screen space after the particles: a colour bar of the speed
// colour map with its values in m/s (five ticks, 0 to speed_max) along the right edge, and the
// simulated time ("t = 1.23 s") in the top-left corner. Text through stb_easy_font (libstb-dev).
// Both keep a margin from the frame's edges. No GL here: the geometry is built on the CPU.
#pragma once

#include <vector>

namespace dfpbf::render {

// Rectangles in pixels, x from the left, y from the top; x1, y1 exclusive.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct OverlayLayout {
  int scale = 1;        // the font's pixel scale (1 up to 360 rows, 2 at 720, 3 at 1080, ...)
  PixelRect bar;        // the colour bar: the bottom row is speed 0, the top row speed_max
  PixelRect time_text;  // where "t = ... s" is drawn
};

OverlayLayout overlay_layout(int width, int height);

// The speed the bar shows at pixel row y (inside layout.bar), linear in speed.
float overlay_bar_speed(const OverlayLayout& layout, int y, float speed_max);

// Triangles (x, y, r, g, b per vertex; pixels from the top-left) for a frame of width x height.
std::vector<float> overlay_triangles(int width, int height, float speed_max, double time_s);

}  // namespace dfpbf::render
