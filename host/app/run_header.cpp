#include "app/run_header.h"

#include <cstdarg>
#include <cstdio>

namespace dfpbf::app {

void print_run_header(const PreparedRun& prepared, const RunHeader& header) {
  for (const std::string& line : header.top) std::printf("%s\n", line.c_str());
  for (const std::string& line : prepared.sampling_notes) std::printf("  %s\n", line.c_str());
  for (const std::string& line : header.middle) std::printf("  %s\n", line.c_str());
  std::printf("  %s\n", describe_wind(prepared.scene.wind).c_str());
  for (const std::string& line : header.bottom) std::printf("  %s\n", line.c_str());
  std::fflush(stdout);
}

std::string format(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, args);
  va_end(args);
  std::string out(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(out.data(), out.size() + 1, fmt, again);
  va_end(again);
  return out;
}

}  // namespace dfpbf::app
