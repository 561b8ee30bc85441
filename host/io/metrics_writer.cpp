#include "io/metrics_writer.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace dfpbf {
namespace {

constexpr long kFlushEvery = 50;  // rows between flushes, so `tail -f` sees progress

// %.9g-style text with as many digits as the value needs to read back exactly (15 usually
// suffice and look tidy; 17 always do). NaN is "nan" whatever its sign bit, since printf
// may write "-nan" and CSV readers disagree on that spelling.
void append_double(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  if (std::isfinite(v) && std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
  out += buf;
}

}  // namespace

std::vector<std::string> MetricsWriter::columns() {
  std::vector<std::string> c = {"step",
                                "time",
                                "dt",
                                "density_iterations",
                                "velocity_iterations",
                                "density_error_mean",
                                "density_max",
                                "divergence_error",
                                "velocity_max",
                                "ms_total"};
  for (int p = 0; p < kPhaseCount; ++p) c.push_back(std::string("ms_") + phase_name(static_cast<Phase>(p)));
  c.push_back("wind");  // 1 where the wind blew in the step, else 0
  c.push_back("substeps");             // equal sub-steps the step was made of (docs/physics.md step 0)
  c.push_back("bounded_corrections");  // corrections the trust region shortened (step 4.6)
  return c;
}

MetricsWriter::MetricsWriter(const std::string& final_path)
    : final_path_(final_path), partial_path_(final_path + ".partial") {
  file_ = std::fopen(partial_path_.c_str(), "w");
  if (!file_) {
    throw std::runtime_error("metrics: cannot open " + partial_path_ + ": " + std::strerror(errno));
  }
  std::string header;
  for (const std::string& name : columns()) {
    if (!header.empty()) header += ',';
    header += name;
  }
  header += '\n';
  check_io(std::fputs(header.c_str(), file_) >= 0, "write");
  // The header goes out at once so an empty-but-started run is recognisable.
  check_io(std::fflush(file_) == 0, "flush");
}

MetricsWriter::~MetricsWriter() {
  if (file_) abandon("interrupted");
}

void MetricsWriter::check_io(bool ok, const char* what) {
  if (ok) return;
  const int err = errno;
  throw std::runtime_error(std::string("metrics: cannot ") + what + " " + partial_path_ + ": " +
                           std::strerror(err));
}

void MetricsWriter::write(const StepReport& r) {
  if (!file_) throw std::logic_error("metrics: write after finish/abandon of " + partial_path_);
  std::string row = std::to_string(r.step);
  const auto add = [&row](double v) {
    row += ',';
    append_double(row, v);
  };
  add(r.time);
  add(r.dt);
  row += ',' + std::to_string(r.density_iterations);
  row += ',' + std::to_string(r.velocity_iterations);
  add(r.density_error);
  add(r.density_max);
  add(r.divergence_error);
  add(r.velocity_max);
  add(r.ms_total);
  for (double ms : r.ms) add(ms);
  row += r.wind ? ",1" : ",0";
  row += ',' + std::to_string(r.substeps);
  row += ',' + std::to_string(r.bounded_corrections);
  row += '\n';
  check_io(std::fputs(row.c_str(), file_) >= 0, "write");
  if (++rows_ % kFlushEvery == 0) check_io(std::fflush(file_) == 0, "flush");
}

void MetricsWriter::finish() {
  if (!file_) throw std::logic_error("metrics: finish after finish/abandon of " + partial_path_);
  std::FILE* f = file_;
  file_ = nullptr;  // whatever happens below, the destructor must not touch it again
  const bool flushed = std::fflush(f) == 0 && !std::ferror(f);
  const int flush_err = errno;
  if (std::fclose(f) != 0 || !flushed) {
    throw std::runtime_error("metrics: cannot write " + partial_path_ + ": " +
                             std::strerror(flushed ? errno : flush_err));
  }
  // rename() replaces the final name atomically: a reader sees the old file or the whole new one.
  if (std::rename(partial_path_.c_str(), final_path_.c_str()) != 0) {
    throw std::runtime_error("metrics: cannot rename " + partial_path_ + " to " + final_path_ + ": " +
                             std::strerror(errno));
  }
}

void MetricsWriter::abandon(const std::string& reason) {
  if (!file_) return;  // already finished or abandoned: the first outcome stands
  abandon_reason_ = reason;
  // No throwing here: abandon runs from the destructor, often while an exception unwinds.
  // The reason is not written into the file, which stays plain CSV for whoever reads it.
  std::fclose(file_);
  file_ = nullptr;
}

}  // namespace dfpbf
