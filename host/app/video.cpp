#include "app/video.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace dfpbf::app {

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::string all = path;
  std::size_t start = 0;
  while (start <= all.size()) {
    const std::size_t end = all.find(':', start);
    std::string dir = all.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/" + program;
    struct stat st{};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

namespace {

// tools/make-video.py of the source tree this program was built from, or "" when it is gone.
std::string make_video_script() {
#if defined(DFPBF_TOOLS_DIR)
  const std::string s = std::string(DFPBF_TOOLS_DIR) + "/make-video.py";
  struct stat st{};
  if (::stat(s.c_str(), &st) == 0 && S_ISREG(st.st_mode)) return s;
#endif
  return "";
}

// Runs argv with stdout and stderr into `log`; the exit status, or -1 when it did not start.
int run_logged(std::vector<std::string> args, const std::string& log) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The last non-empty line of a file.
std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

// Without ffmpeg: tools/make-video.py, which falls back to Python's OpenCV (the GPU machine has
// OpenCV and no ffmpeg). Returns false, r untouched, when there is no python3 or no script.
bool video_through_script(const std::string& frames_dir, const std::string& out_path, double fps,
                          const std::string& later, VideoResult& r) {
  const std::string python = find_on_path("python3"), script = make_video_script();
  if (python.empty() || script.empty()) return false;
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  const std::string log = out_path + ".log.partial";
  const int code = run_logged({python, script, frames_dir, out_path, "--fps", rate}, log);
  const std::string said = last_line(log);
  std::error_code ec;
  std::filesystem::remove(log, ec);
  if (code == 0 && std::filesystem::exists(out_path)) {
    // make-video.py's last line: "make-video: OUT: N frames at F a second, CODEC through ..."
    const std::size_t how = said.find(" a second, ");
    r.made = true;
    r.message = "video: " + out_path + " (ffmpeg was not found; " +
                (how == std::string::npos ? said : said.substr(how + 11)) + ", " + rate + " frames a second)";
    return true;
  }
  r.message = "video: ffmpeg was not found on the PATH and tools/make-video.py made none (" + said +
              "), so no video.mp4; make it later with " + later;
  return true;
}

}  // namespace

VideoResult make_video(const std::string& frames_dir, const std::string& out_path, double fps) {
  VideoResult r;
  const std::string later = "tools/make-video.py " + frames_dir + " " + out_path + " --fps " + [&] {
    char b[32];
    std::snprintf(b, sizeof b, "%g", fps);
    return std::string(b);
  }();
  const std::string ffmpeg = find_on_path("ffmpeg");
  if (ffmpeg.empty()) {
    if (video_through_script(frames_dir, out_path, fps, later, r)) return r;
    r.message = "video: ffmpeg was not found on the PATH, so no video.mp4; make it later with " + later;
    return r;
  }
  r.ffmpeg_found = true;
  const std::string partial = out_path + ".partial";
  std::error_code ec;
  std::filesystem::remove(partial, ec);
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  std::vector<std::string> args = {ffmpeg, "-nostdin", "-hide_banner", "-loglevel", "error", "-y",
                                   "-framerate", rate, "-start_number", "0",
                                   "-i", frames_dir + "/frame_%05d.png",
                                   "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                   "-c:v", "libx264", "-pix_fmt", "yuv420p", "-movflags", "+faststart",
                                   "-f", "mp4", partial};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, ffmpeg.c_str(), nullptr, nullptr, argv.data(), environ);
  int status = 0;
  if (spawned != 0) {
    r.message = "video: cannot start " + ffmpeg + ": " + std::strerror(spawned) + "; make it later with " + later;
    return r;
  }
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::filesystem::remove(partial, ec);
    r.message = "video: ffmpeg failed (" +
                (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status)) : std::string("killed")) +
                "), so no video.mp4; make it later with " + later;
    return r;
  }
  std::filesystem::rename(partial, out_path, ec);
  if (ec) {
    std::filesystem::remove(partial, ec);
    r.message = "video: cannot rename " + partial + " to " + out_path + ": " + ec.message();
    return r;
  }
  r.made = true;
  r.message = "video: " + out_path + " (H.264, yuv420p, " + rate + " frames a second)";
  return r;
}

}  // namespace dfpbf::app
