// DIR/video.mp4 from DIR/frames/frame_NNNNN.png, through ffmpeg where it is on the PATH
// (H.264, yuv420p, even dimensions, +faststart: plays in a browser); without ffmpeg through
// tools/make-video.py of the source tree, which uses Python's OpenCV (its message names the
// codec), where python3 is on the PATH and has cv2. Written as
// video.mp4.partial and renamed, so a failed encode never leaves a complete-looking video.
#pragma once

#include <string>

namespace dfpbf::app {

// The full path of PROGRAM in a PATH directory, or "" when there is none.
std::string find_on_path(const std::string& program);

struct VideoResult {
  bool made = false;
  bool ffmpeg_found = false;
  std::string message;  // one line: where the video is, or why there is none and how to make it
};

// Assembles frames_dir/frame_%05d.png at fps frames a second into out_path.
VideoResult make_video(const std::string& frames_dir, const std::string& out_path, double fps);

}  // namespace dfpbf::app
