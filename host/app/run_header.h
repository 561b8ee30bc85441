// The start every scene-running command shares after prepare_run(): the header on stdout that
// says what runs (the command's own lines, the fluid blocks as sampled, the wind).
#pragma once

#include "app/commands.h"

#include <string>
#include <vector>

namespace dfpbf::app {

struct RunHeader {
  std::vector<std::string> top;     // the command's first lines, printed as they are
  std::vector<std::string> middle;  // after the sampling notes, indented by two
  std::vector<std::string> bottom;  // after the wind line, indented by two
};

// The top lines, the sampling notes, the middle lines, the wind, the bottom lines; flushed.
void print_run_header(const PreparedRun& prepared, const RunHeader& header);

// printf into a std::string.
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

}  // namespace dfpbf::app
