// PNG files through stb_image_write, written to NAME.partial and renamed, so that a frame is
// whole or absent.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dfpbf::render {

// rgba: width * height * 4 bytes, rows bottom first (as glReadPixels gives them) when
// bottom_up, top first otherwise. Throws RenderError naming the path when it cannot write.
void write_png_rgba(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba,
                    bool bottom_up);

}  // namespace dfpbf::render
