// Video through the ffmpeg command line (rendering-notes.md): raw BGRA frames piped into libx264
// (yuv420p, faststart, so browsers play it), and a GIF preview made from the MP4 with its own
// palette. ffmpeg is started with an argument vector (no shell, no fixed-size command buffer), dies
// with wirewave (PR_SET_PDEATHSIG) and is killed when a run stops early. ffmpeg missing is refused
// before a run (exit 2); ffmpeg failing is a RunError with what to do.
#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "wirewave/error.h"
#include "wirewave/interrupt.h"
#include "wirewave/render.h"

namespace wirewave {

namespace {
std::string fmt(double x) {
  std::ostringstream o;
  o.precision(6);
  o << x;
  return o.str();
}

// ffmpeg's path on the PATH, "" when it is not there
std::string ffmpeg_path() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string d = dirs.substr(start, end - start);
    const std::string exe = (d.empty() ? "." : d) + "/ffmpeg";
    struct stat st {};
    if (::stat(exe.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(exe.c_str(), X_OK) == 0) return exe;
    start = end + 1;
  }
  return "";
}

// start ffmpeg with `args`; with `stdin_fd` >= 0 that is its standard input. The child dies
// with this process and leaves SIGINT/SIGTERM at their defaults.
pid_t spawn_ffmpeg(const std::vector<std::string>& args, int stdin_fd, int close_fd) {
  const std::string exe = ffmpeg_path();
  if (exe.empty()) throw RunError("ffmpeg is not installed (apt-get install ffmpeg)");
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>("ffmpeg"));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw RunError("cannot start ffmpeg (fork failed)");
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    default_interrupt_handlers();
    std::signal(SIGPIPE, SIG_DFL);
    if (stdin_fd >= 0) ::dup2(stdin_fd, STDIN_FILENO);
    if (stdin_fd >= 0) ::close(stdin_fd);
    if (close_fd >= 0) ::close(close_fd);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

// wait for a child; its exit status, or -1 when a signal ended it
int wait_child(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

bool ffmpeg_available() { return !ffmpeg_path().empty(); }

void require_ffmpeg(const std::string& what) {
  if (!ffmpeg_available())
    throw scene_error(
        {"--format", 0, 0}, "--format",
        "ffmpeg is not installed (apt-get install ffmpeg), and " + what + " needs it (--format png does not)");
}

VideoWriter::VideoWriter(const std::string& path, int w, int h, double fps, VideoEncoding encoding) : path_(path) {
  require_ffmpeg("the video " + path);
  if (w % 2 || h % 2)
    throw RunError("H.264 needs an even width and height (got " + std::to_string(w) + " x " + std::to_string(h) + ")");
  std::signal(SIGPIPE, SIG_IGN);  // a dying ffmpeg must give an error, not kill us
  const bool fast = encoding == VideoEncoding::Fast;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw RunError("cannot start ffmpeg (no pipe)");
  try {
    pid_ = spawn_ffmpeg({"-y",
                         "-loglevel",
                         "error",
                         "-f",
                         "rawvideo",
                         "-pix_fmt",
                         "bgra",
                         "-s",
                         std::to_string(w) + "x" + std::to_string(h),
                         "-r",
                         fmt(fps),
                         "-i",
                         "-",
                         "-c:v",
                         "libx264",
                         "-preset",
                         fast ? "ultrafast" : "veryfast",
                         "-crf",
                         fast ? "28" : "23",
                         "-pix_fmt",
                         "yuv420p",
                         "-movflags",
                         "+faststart",
                         path},
                        fds[0], fds[1]);
  } catch (...) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw;
  }
  ::close(fds[0]);
  fd_ = fds[1];
  frame_bytes_ = static_cast<std::size_t>(w) * h * 4;
}

VideoWriter::~VideoWriter() {
  // not closed: the run stopped early, so the half-made video is abandoned and ffmpeg killed
  if (fd_ >= 0) ::close(fd_);
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    wait_child(pid_);
  }
}

void VideoWriter::add(const std::vector<std::uint8_t>& bgra) {
  check_interrupt();
  if (fd_ < 0) throw RunError("the video " + path_ + " is already closed");
  if (bgra.size() != frame_bytes_) throw RunError("a frame of the wrong size for " + path_);
  std::size_t off = 0;
  while (off < bgra.size()) {
    const ssize_t n = ::write(fd_, bgra.data() + off, bgra.size() - off);
    if (n < 0 && errno == EINTR) {
      check_interrupt();
      continue;
    }
    if (n <= 0) throw RunError("ffmpeg stopped taking frames for " + path_);
    off += static_cast<std::size_t>(n);
  }
}

void VideoWriter::close() {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  const int status = wait_child(pid_);
  pid_ = -1;
  if (status != 0) check_interrupt();  // Ctrl-C reached ffmpeg too: an interruption, not a failure
  if (status != 0) throw RunError("ffmpeg failed to write " + path_);
}

void gif_from_video(const std::string& mp4, const std::string& gif, int width, double fps) {
  require_ffmpeg("the GIF " + gif);
  const pid_t pid = spawn_ffmpeg({"-y", "-loglevel", "error", "-i", mp4, "-vf",
                                  "fps=" + fmt(fps) + ",scale=" + std::to_string(width) +
                                      ":-1:flags=lanczos,split[a][b];[a]palettegen=max_colors=128[p];[b][p]paletteuse="
                                      "dither=bayer",
                                  "-loop", "0", gif},
                                 -1, -1);
  // wait, but stop (and kill ffmpeg) on SIGINT/SIGTERM
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, 0);
    if (r == pid) break;
    if (errno != EINTR) throw RunError("lost ffmpeg while making the GIF " + gif);
    if (interrupt_signal()) {
      ::kill(pid, SIGKILL);
      wait_child(pid);
      check_interrupt();
    }
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    check_interrupt();  // Ctrl-C reached ffmpeg too: an interruption, not a failure
    throw RunError("ffmpeg failed to make the GIF " + gif);
  }
}

}  // namespace wirewave
