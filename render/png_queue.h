// PNG encoding on worker threads: the caller hands over a frame's pixels and goes on; a small
// bounded queue (capacity frames waiting) makes it wait only when the encoders fall behind.
// Several workers encode frames side by side (one stb_image_write PNG is single-threaded and
// takes longer than a frame at 1080p); each frame is its own file, so order does not matter.
// Each file is written through write_png_rgba (PATH.partial, then a rename). finish() writes
// everything queued before it returns; so does the destructor.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace dfpbf::render {

class PngQueue {
 public:
  explicit PngQueue(std::size_t capacity = 3, int workers = 1);
  // Workers worth having on this machine: a core left for the simulation, at most 8.
  static int default_workers();
  ~PngQueue();  // finish(), errors dropped (call finish() to see them)
  PngQueue(const PngQueue&) = delete;
  PngQueue& operator=(const PngQueue&) = delete;

  // Queues PATH from rgba (width * height * 4 bytes, bottom row first when bottom_up). Blocks
  // while capacity frames wait. Throws RenderError when an earlier frame could not be written.
  // `tag` names the frame in encode_times().
  void push(std::string path, std::shared_ptr<const std::vector<uint8_t>> rgba, int width, int height,
            bool bottom_up, long tag = -1);
  // Writes every queued frame and stops the worker; throws the first write error. Idempotent.
  void finish();

  long written() const;           // files written
  double encode_ms() const;       // their total encoding + writing time on the worker
  double wait_ms() const { return wait_ms_; }  // total time push() waited for room (caller's thread)
  // Each written frame's encoding + writing time on its worker, by tag, in the order finished.
  struct EncodeTime {
    long tag;
    double ms;
  };
  std::vector<EncodeTime> encode_times() const;

 private:
  struct Job {
    std::string path;
    std::shared_ptr<const std::vector<uint8_t>> rgba;
    int width, height;
    bool bottom_up;
    long tag;
  };
  void work();
  void rethrow_locked();

  const std::size_t capacity_;
  mutable std::mutex m_;
  std::condition_variable changed_;
  std::deque<Job> jobs_;
  bool stopping_ = false;
  std::exception_ptr error_;
  long written_ = 0;
  double encode_ms_ = 0.0, wait_ms_ = 0.0;
  std::vector<EncodeTime> encode_times_;
  std::vector<std::thread> workers_;
};

}  // namespace dfpbf::render
