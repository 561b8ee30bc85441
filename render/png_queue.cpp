#include "render/png_queue.h"
#include "render/png_writer.h"
#include "render/render_error.h"

#include <algorithm>
#include <chrono>

namespace dfpbf::render {

PngQueue::PngQueue(std::size_t capacity, int workers) : capacity_(capacity < 1 ? 1 : capacity) {
  for (int i = 0; i < (workers < 1 ? 1 : workers); ++i) workers_.emplace_back([this] { work(); });
}

int PngQueue::default_workers() {
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(cores - 1, 1, 8);
}

PngQueue::~PngQueue() {
  try {
    finish();
  } catch (...) {
  }
}

void PngQueue::rethrow_locked() {
  if (error_) {
    std::exception_ptr e = error_;
    error_ = nullptr;  // reported once
    std::rethrow_exception(e);
  }
}

void PngQueue::push(std::string path, std::shared_ptr<const std::vector<uint8_t>> rgba, int width, int height,
                    bool bottom_up, long tag) {
  using clock = std::chrono::steady_clock;
  std::unique_lock<std::mutex> lock(m_);
  if (stopping_) throw RenderError("PngQueue::push after finish(): " + path);
  const auto t0 = clock::now();
  changed_.wait(lock, [&] { return jobs_.size() < capacity_ || error_; });
  wait_ms_ += std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  rethrow_locked();
  jobs_.push_back(Job{std::move(path), std::move(rgba), width, height, bottom_up, tag});
  changed_.notify_all();
}

void PngQueue::finish() {
  {
    std::unique_lock<std::mutex> lock(m_);
    stopping_ = true;
    changed_.notify_all();
  }
  for (std::thread& w : workers_)
    if (w.joinable()) w.join();
  std::unique_lock<std::mutex> lock(m_);
  rethrow_locked();
}

long PngQueue::written() const {
  std::lock_guard<std::mutex> lock(m_);
  return written_;
}

double PngQueue::encode_ms() const {
  std::lock_guard<std::mutex> lock(m_);
  return encode_ms_;
}

std::vector<PngQueue::EncodeTime> PngQueue::encode_times() const {
  std::lock_guard<std::mutex> lock(m_);
  return encode_times_;
}

void PngQueue::work() {
  using clock = std::chrono::steady_clock;
  std::unique_lock<std::mutex> lock(m_);
  for (;;) {
    changed_.wait(lock, [&] { return !jobs_.empty() || stopping_; });
    if (jobs_.empty()) return;  // stopping, and everything written
    Job job = std::move(jobs_.front());
    jobs_.pop_front();
    changed_.notify_all();  // room for the next push
    lock.unlock();
    const auto t0 = clock::now();
    std::exception_ptr failed;
    try {
      write_png_rgba(job.path, job.width, job.height, *job.rgba, job.bottom_up);
    } catch (...) {
      failed = std::current_exception();
    }
    const double ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
    lock.lock();
    encode_ms_ += ms;
    if (failed) {
      if (!error_) error_ = failed;
    } else {
      ++written_;
      encode_times_.push_back(EncodeTime{job.tag, ms});
    }
    changed_.notify_all();
  }
}

}  // namespace dfpbf::render
