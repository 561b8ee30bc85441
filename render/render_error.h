// What the renderer throws when it cannot start or draw: the message names what is missing.
#pragma once

#include <stdexcept>

namespace dfpbf::render {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dfpbf::render
