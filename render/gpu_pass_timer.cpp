#include "render/gpu_pass_timer.h"

#include <glad/gl.h>

#include <algorithm>
#include <cstdio>
#include <utility>

namespace dfpbf::render {
namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
}  // namespace

GpuPassTimer::GpuPassTimer(std::vector<std::string> pass_names) : names_(std::move(pass_names)), ms_(names_.size()) {
  for (auto& q : queries_) {
    q.resize(names_.size() + 1);
    glGenQueries(static_cast<GLsizei>(q.size()), q.data());
  }
}

GpuPassTimer::~GpuPassTimer() {
  for (auto& q : queries_) glDeleteQueries(static_cast<GLsizei>(q.size()), q.data());
}

void GpuPassTimer::collect(int set) {
  if (!pending_[set]) return;
  pending_[set] = false;
  std::vector<GLuint64> stamp(queries_[set].size());
  for (std::size_t k = 0; k < stamp.size(); ++k) glGetQueryObjectui64v(queries_[set][k], GL_QUERY_RESULT, &stamp[k]);
  for (std::size_t p = 0; p < names_.size(); ++p) ms_[p].push_back(1e-6 * static_cast<double>(stamp[p + 1] - stamp[p]));
  total_ms_.push_back(1e-6 * static_cast<double>(stamp.back() - stamp.front()));
}

void GpuPassTimer::begin_frame() {
  set_ = 1 - set_;
  collect(set_);
  glQueryCounter(queries_[set_][0], GL_TIMESTAMP);
  in_frame_ = true;
}

void GpuPassTimer::end_pass(std::size_t pass) {
  if (!in_frame_ || pass >= names_.size()) return;  // a pass drawn outside a timed frame
  glQueryCounter(queries_[set_][pass + 1], GL_TIMESTAMP);
  if (pass + 1 == names_.size()) pending_[set_] = true, in_frame_ = false;
}

std::string GpuPassTimer::summary() {
  collect(1 - set_);
  collect(set_);
  std::string s;
  char buf[96];
  for (std::size_t p = 0; p < names_.size(); ++p) {
    std::snprintf(buf, sizeof buf, "%s %.3f ms, ", names_[p].c_str(), median(ms_[p]));
    s += buf;
  }
  std::snprintf(buf, sizeof buf, "total %.3f ms (medians of %zu frames)", median(total_ms_), total_ms_.size());
  return s + buf;
}

}  // namespace dfpbf::render
