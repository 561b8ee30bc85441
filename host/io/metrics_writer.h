// metrics.csv: one row per step, written to <final>.partial while the run goes on and renamed
// to the final name only by finish(), so only a finished run has a metrics.csv.
#pragma once

#include "engine/step_report.h"

#include <cstdio>
#include <string>
#include <vector>

namespace dfpbf {

class MetricsWriter {
 public:
  // Opens final_path + ".partial" and writes the header; throws std::runtime_error on failure.
  explicit MetricsWriter(const std::string& final_path);
  ~MetricsWriter();  // abandon("interrupted") unless finish() or abandon() was called
  MetricsWriter(const MetricsWriter&) = delete;
  MetricsWriter& operator=(const MetricsWriter&) = delete;

  // One row; doubles round-trip exactly, NaN is written as "nan". Flushes every 50 rows.
  void write(const StepReport& r);
  // Flushes, closes and renames the .partial file to the final name.
  void finish();
  // Closes and leaves the .partial file (for inspection); nothing appears under the final name.
  void abandon(const std::string& reason);

  static std::vector<std::string> columns();

  const std::string& final_path() const { return final_path_; }
  const std::string& partial_path() const { return partial_path_; }
  // Why the run was abandoned; empty unless abandon() closed the file.
  const std::string& abandon_reason() const { return abandon_reason_; }

 private:
  void check_io(bool ok, const char* what);

  std::string final_path_;
  std::string partial_path_;
  std::FILE* file_ = nullptr;  // null once finished or abandoned
  long rows_ = 0;
  std::string abandon_reason_;
};

}  // namespace dfpbf
