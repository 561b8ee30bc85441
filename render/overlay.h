// The frame's overlay, drawn in screen space after the particles: a colour bar of the speed
// colour map with its values in m/s (five ticks, speed_min to speed_max) along the right edge,
// and the simulated time ("t = 1.23 s") in the top-left corner. The tick marks sit on the bar's
// left side and the labels on its right, a gap from the bar, so that no dash stands before a
// number (a tick beside its label read as a minus sign). Text through stb_easy_font (libstb-dev).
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
  PixelRect bar;        // the colour bar: the bottom row is speed_min, the top row speed_max
  PixelRect time_text;  // where "t = ... s" is drawn
};

OverlayLayout overlay_layout(int width, int height);

// The speed the bar shows at pixel row y (inside layout.bar), linear in speed.
float overlay_bar_speed(const OverlayLayout& layout, int y, float speed_min, float speed_max);
inline float overlay_bar_speed(const OverlayLayout& layout, int y, float speed_max) {
  return overlay_bar_speed(layout, y, 0.0f, speed_max);
}

// Where tick k (0 at the bottom, kOverlayTicks - 1 at the top) is drawn: its mark, left of the
// bar, and the left edge of its label, right of the bar.
constexpr int kOverlayTicks = 5;
PixelRect overlay_tick_mark(const OverlayLayout& layout, int k);
int overlay_label_x(const OverlayLayout& layout);

// Triangles (x, y, r, g, b per vertex; pixels from the top-left) for a frame of width x height;
// without the colour bar where the frame's colours are not speeds (the water style without its
// speed tint); dark text over a light background (the water style's sky).
std::vector<float> overlay_triangles(int width, int height, float speed_min, float speed_max, double time_s,
                                     bool colour_bar = true, bool dark_text = false);

}  // namespace dfpbf::render
