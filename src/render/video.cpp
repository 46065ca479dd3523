// Video through the ffmpeg command line (rendering-notes.md): raw BGRA frames piped into libx264
// (yuv420p, faststart, so browsers play it), and a GIF preview made from the MP4 with its own
// palette. ffmpeg missing or failing is a RunError with what to do.
#include <csignal>
#include <cstdio>
#include <cstdlib>

#include "wirewave/error.h"
#include "wirewave/render.h"

namespace wirewave {

namespace {
std::string quoted(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}
}  // namespace

bool ffmpeg_available() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

void require_ffmpeg(const std::string& what) {
  if (!ffmpeg_available())
    throw RunError("ffmpeg is not installed (apt-get install ffmpeg), and " + what + " needs it; --format png does not");
}

VideoWriter::VideoWriter(const std::string& path, int w, int h, double fps) : path_(path) {
  require_ffmpeg("the video " + path);
  if (w % 2 || h % 2) throw RunError("H.264 needs an even width and height (got " + std::to_string(w) + " x " + std::to_string(h) + ")");
  std::signal(SIGPIPE, SIG_IGN);  // a dying ffmpeg must give an error, not kill us
  char cmd[512];
  std::snprintf(cmd, sizeof cmd,
                "ffmpeg -y -loglevel error -f rawvideo -pix_fmt bgra -s %dx%d -r %.6g -i - -c:v libx264 -preset veryfast "
                "-pix_fmt yuv420p -movflags +faststart %s",
                w, h, fps, quoted(path).c_str());
  pipe_ = ::popen(cmd, "w");
  if (!pipe_) throw RunError("cannot start ffmpeg");
  frame_bytes_ = static_cast<std::size_t>(w) * h * 4;
}

VideoWriter::~VideoWriter() {
  if (pipe_) ::pclose(pipe_);
}

void VideoWriter::add(const std::vector<std::uint8_t>& bgra) {
  if (!pipe_) throw RunError("the video " + path_ + " is already closed");
  if (bgra.size() != frame_bytes_ || std::fwrite(bgra.data(), 1, bgra.size(), pipe_) != bgra.size())
    throw RunError("ffmpeg stopped taking frames for " + path_);
}

void VideoWriter::close() {
  if (!pipe_) return;
  const int status = ::pclose(pipe_);
  pipe_ = nullptr;
  if (status != 0) throw RunError("ffmpeg failed to write " + path_);
}

void gif_from_video(const std::string& mp4, const std::string& gif, int width, double fps) {
  require_ffmpeg("the GIF " + gif);
  char cmd[768];
  std::snprintf(cmd, sizeof cmd,
                "ffmpeg -y -loglevel error -i %s -vf \"fps=%.6g,scale=%d:-1:flags=lanczos,split[a][b];[a]palettegen=max_"
                "colors=128[p];[b][p]paletteuse=dither=bayer\" -loop 0 %s",
                quoted(mp4).c_str(), fps, width, quoted(gif).c_str());
  if (std::system(cmd) != 0) throw RunError("ffmpeg failed to make the GIF " + gif);
}

}  // namespace wirewave
