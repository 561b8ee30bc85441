#!/usr/bin/env python3
"""Makes an MP4 from a frames folder (frame_NNNNN.png, as `dfpbf run` writes them).

    tools/make-video.py FRAMES_DIR OUT.mp4 [--fps 30]

With ffmpeg on the PATH: H.264 (libx264), yuv420p, even dimensions, +faststart (plays in a
browser). Without it, Python's OpenCV (cv2.VideoWriter, codec 'avc1' = H.264 where the OpenCV
build has it, else 'mp4v' = MPEG-4 Part 2); the codec used is printed. Neither: exit 2 with a
message naming both. The video is written as OUT.partial.mp4 (OUT without its .mp4, then
.partial.mp4) and renamed when complete: the name says it is unfinished and still ends in .mp4,
because OpenCV picks the container from the extension and opens no writer for 'x.mp4.partial'.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

FRAME = re.compile(r"^frame_(\d{5})\.png$")


def frames_in(folder):
    names = sorted(n for n in os.listdir(folder) if FRAME.match(n))
    return [os.path.join(folder, n) for n in names]


def partial_name(out):
    """video.mp4 -> video.partial.mp4 (and clip -> clip.partial.mp4): ends in .mp4 for OpenCV."""
    root, ext = os.path.splitext(out)
    return (root if ext.lower() == ".mp4" else out) + ".partial.mp4"


def with_ffmpeg(ffmpeg, folder, partial, fps):
    first = min(int(FRAME.match(os.path.basename(p)).group(1)) for p in frames_in(folder))
    cmd = [ffmpeg, "-nostdin", "-hide_banner", "-loglevel", "error", "-y",
           "-framerate", "%g" % fps, "-start_number", str(first),
           "-i", os.path.join(folder, "frame_%05d.png"),
           "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
           "-c:v", "libx264", "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", partial]
    subprocess.run(cmd, check=True)
    return "H.264 (libx264, yuv420p) through ffmpeg"


def with_opencv(cv2, paths, partial, fps):
    first = cv2.imread(paths[0])
    if first is None:
        raise RuntimeError("cannot read " + paths[0])
    h, w = first.shape[:2]
    W, H = w + (w % 2), h + (h % 2)
    for fourcc in ("avc1", "mp4v"):
        writer = cv2.VideoWriter(partial, cv2.VideoWriter_fourcc(*fourcc), fps, (W, H))
        if writer.isOpened():
            break
        writer.release()
    else:
        raise RuntimeError("OpenCV could open no MP4 writer ('avc1' or 'mp4v'): this OpenCV has no MP4 "
                           "encoder; install ffmpeg (Debian: apt-get install ffmpeg)")
    for p in paths:
        img = cv2.imread(p)
        if img is None:
            writer.release()
            raise RuntimeError("cannot read " + p)
        if img.shape[:2] != (H, W):
            img = cv2.copyMakeBorder(img, 0, H - img.shape[0], 0, W - img.shape[1], cv2.BORDER_REPLICATE)
        writer.write(img)
    writer.release()
    return "%s through OpenCV %s" % ("H.264 ('avc1')" if fourcc == "avc1" else "MPEG-4 Part 2 ('mp4v')",
                                     cv2.__version__)


def main():
    ap = argparse.ArgumentParser(description="Make an MP4 from a folder of frame_NNNNN.png files.")
    ap.add_argument("frames_dir")
    ap.add_argument("out")
    ap.add_argument("--fps", type=float, default=30.0)
    a = ap.parse_args()
    if a.fps <= 0:
        ap.error("--fps must be positive")
    if not os.path.isdir(a.frames_dir):
        print("make-video: %s is not a folder" % a.frames_dir, file=sys.stderr)
        return 2
    paths = frames_in(a.frames_dir)
    if not paths:
        print("make-video: no frame_NNNNN.png in %s" % a.frames_dir, file=sys.stderr)
        return 2
    # Checked here: OpenCV only says it opened no writer, which would read as a missing encoder.
    folder = os.path.dirname(os.path.abspath(a.out))
    if os.path.isdir(a.out):
        print("make-video: %s is a folder; give the video's file name (OUT.mp4)" % a.out, file=sys.stderr)
        return 2
    if not os.path.isdir(folder):
        print("make-video: cannot write %s: the folder %s does not exist" % (a.out, folder), file=sys.stderr)
        return 2
    if not os.access(folder, os.W_OK):
        print("make-video: cannot write %s: the folder %s is not writable" % (a.out, folder), file=sys.stderr)
        return 2
    partial = partial_name(a.out)
    ffmpeg = shutil.which("ffmpeg")
    cv2 = None
    if not ffmpeg:
        try:
            import cv2  # noqa: F811
        except ImportError:
            print("make-video: neither ffmpeg (not on the PATH; Debian: apt-get install ffmpeg) nor Python's "
                  "OpenCV (no module cv2; Debian: apt-get install python3-opencv) is available", file=sys.stderr)
            return 2
    try:
        how = with_ffmpeg(ffmpeg, a.frames_dir, partial, a.fps) if ffmpeg else with_opencv(cv2, paths, partial, a.fps)
        os.replace(partial, a.out)
    except (subprocess.CalledProcessError, RuntimeError, OSError) as e:
        if os.path.exists(partial):
            os.remove(partial)
        print("make-video: failed: %s" % e, file=sys.stderr)
        return 1
    print("make-video: %s: %d frames at %g a second, %s" % (a.out, len(paths), a.fps, how))
    return 0


if __name__ == "__main__":
    sys.exit(main())
