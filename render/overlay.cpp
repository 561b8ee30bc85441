#include "render/overlay.h"
#include "render/colour_map.h"

#include <stb_easy_font.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace dfpbf::render {

namespace {

constexpr float kTextGrey = 0.92f;
constexpr float kDarkText = 0.08f;  // on the water style's light sky
constexpr int kLabelChars = 5;  // "12.34"

int text_width(const std::string& text);

void push_vertex(std::vector<float>& v, float x, float y, const Rgb& c) {
  v.insert(v.end(), {x, y, c[0], c[1], c[2]});
}

void push_rect(std::vector<float>& v, float x0, float y0, float x1, float y1, const Rgb& top, const Rgb& bottom) {
  push_vertex(v, x0, y0, top);
  push_vertex(v, x1, y0, top);
  push_vertex(v, x1, y1, bottom);
  push_vertex(v, x0, y0, top);
  push_vertex(v, x1, y1, bottom);
  push_vertex(v, x0, y1, bottom);
}

// stb_easy_font's quads (at scale 1, from (0, 0)) as triangles at (x, y), scaled.
void push_text(std::vector<float>& v, const std::string& text, float x, float y, int scale, const Rgb& colour) {
  static thread_local std::vector<char> buffer;
  buffer.resize(1024 + text.size() * 64 * 24);  // 64 bytes a quad, at most ~20 quads a character
  std::string copy = text;
  const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer.data(), static_cast<int>(buffer.size()));
  const float* q = reinterpret_cast<const float*>(buffer.data());  // x, y, z, colour (4 bytes) per vertex
  for (int i = 0; i < quads; ++i) {
    const float* a = q + 16 * i;
    float px[4], py[4];
    for (int k = 0; k < 4; ++k) {
      px[k] = x + a[4 * k] * scale;
      py[k] = y + a[4 * k + 1] * scale;
    }
    for (int k : {0, 1, 2, 0, 2, 3}) push_vertex(v, px[k], py[k], colour);
  }
}

}  // namespace

namespace {

int text_width(const std::string& text) {
  std::string copy = text;
  return stb_easy_font_width(copy.data());
}

std::string label(float value, float speed_max) {
  char s[32];
  std::snprintf(s, sizeof s, speed_max >= 10.0f ? "%.1f" : "%.2f", value);
  return s;
}

}  // namespace

OverlayLayout overlay_layout(int width, int height) {
  OverlayLayout l;
  l.scale = std::max(1, static_cast<int>(std::lround(height / 360.0)));
  const int s = l.scale;
  const int margin = std::max(4, height / 40);
  const int label_w = (text_width(std::string(kLabelChars, '0')) + 4) * s;
  const int bar_w = std::max(4, 5 * s + 2);
  l.bar.x1 = width - margin - label_w;
  l.bar.x0 = l.bar.x1 - bar_w;
  l.bar.y0 = margin + 12 * s;  // the "m/s" title above it
  l.bar.y1 = l.bar.y0 + std::max(8, static_cast<int>(height * 0.45));
  l.time_text.x0 = margin;
  l.time_text.y0 = margin;
  l.time_text.x1 = margin + text_width("t = 000.00 s") * s;
  l.time_text.y1 = margin + 8 * s;
  return l;
}

float overlay_bar_speed(const OverlayLayout& l, int y, float speed_min, float speed_max) {
  const float h = static_cast<float>(l.bar.y1 - l.bar.y0);
  const float f = (static_cast<float>(l.bar.y1 - y) - 0.5f) / h;
  return speed_min + std::clamp(f, 0.0f, 1.0f) * (speed_max - speed_min);
}

PixelRect overlay_tick_mark(const OverlayLayout& l, int k) {
  const int s = l.scale;
  const float h = static_cast<float>(l.bar.y1 - l.bar.y0);
  const float f = static_cast<float>(k) / (kOverlayTicks - 1);
  const int y = static_cast<int>(std::lround(l.bar.y1 - f * h));
  const int y0 = std::min(y, l.bar.y1 - s);  // the bottom tick stays on the bar's last row
  return PixelRect{l.bar.x0 - 3 * s, y0, l.bar.x0, y0 + s};
}

int overlay_label_x(const OverlayLayout& l) { return l.bar.x1 + 3 * l.scale; }

namespace {

// The colour bar with its ticks, labels and unit (the particle style's).
void push_colour_bar(std::vector<float>& v, const OverlayLayout& l, float speed_min, float speed_max, Rgb grey) {
  const int s = l.scale;
  // The bar, linear in speed: many thin bands so that the non-linear map is followed closely.
  const int bands = std::max(1, std::min(128, l.bar.y1 - l.bar.y0));
  const float h = static_cast<float>(l.bar.y1 - l.bar.y0);
  for (int b = 0; b < bands; ++b) {
    const float f0 = static_cast<float>(b) / bands, f1 = static_cast<float>(b + 1) / bands;  // from the bottom
    const float y_bottom = l.bar.y1 - f0 * h, y_top = l.bar.y1 - f1 * h;
    const float span = speed_max - speed_min;
    push_rect(v, static_cast<float>(l.bar.x0), y_top, static_cast<float>(l.bar.x1), y_bottom,
              speed_colour(speed_min + f1 * span, speed_min, speed_max),
              speed_colour(speed_min + f0 * span, speed_min, speed_max));
  }
  // Tick marks on the bar's left, their labels on its right (centred on the tick's row); the
  // unit above the bar.
  for (int k = 0; k < kOverlayTicks; ++k) {
    const PixelRect t = overlay_tick_mark(l, k);
    push_rect(v, static_cast<float>(t.x0), static_cast<float>(t.y0), static_cast<float>(t.x1),
              static_cast<float>(t.y1), grey, grey);
    const float f = static_cast<float>(k) / (kOverlayTicks - 1);
    push_text(v, label(speed_min + f * (speed_max - speed_min), speed_max), static_cast<float>(overlay_label_x(l)),
              static_cast<float>(t.y0 - 3 * s), s, grey);
  }
  push_text(v, "m/s", static_cast<float>(l.bar.x0), static_cast<float>(l.bar.y0 - 12 * s), s, grey);
}

}  // namespace

std::vector<float> overlay_triangles(int width, int height, float speed_min, float speed_max, double time_s,
                                     bool colour_bar, bool dark_text) {
  const OverlayLayout l = overlay_layout(width, height);
  const int s = l.scale;
  const float g = dark_text ? kDarkText : kTextGrey;
  const Rgb grey{g, g, g};
  std::vector<float> v;
  v.reserve(40000);

  if (colour_bar) push_colour_bar(v, l, speed_min, speed_max, grey);
  char t[48];
  std::snprintf(t, sizeof t, "t = %.2f s", time_s);
  push_text(v, t, static_cast<float>(l.time_text.x0), static_cast<float>(l.time_text.y0), s, grey);
  return v;
}

}  // namespace dfpbf::render
