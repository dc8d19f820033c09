#include "render/video_encoder.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>
#include <stdexcept>
#include <vector>

namespace cablesim::render {

VideoEncoder::VideoEncoder(const std::string& path, int width, int height, int fps, int crf,
                           const std::string& preset)
    : width_(width), height_(height) {
  if (width < 2 || height < 2 || width % 2 || height % 2)
    throw std::invalid_argument("video encoder: width and height must be even, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  if (fps < 1) throw std::invalid_argument("video encoder: fps must be >= 1");
  if (crf < 0 || crf > 51) throw std::invalid_argument("video encoder: crf must be in [0, 51]");

  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::string rate = std::to_string(fps);
  const std::string quality = std::to_string(crf);
  std::vector<std::string> args = {
      "ffmpeg", "-nostdin", "-hide_banner", "-loglevel", "error", "-y",
      "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size, "-r", rate, "-i", "-",
      "-c:v", "libx264", "-preset", preset, "-crf", quality, "-pix_fmt", "yuv420p",
      "-movflags", "+faststart", path};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("video encoder: pipe failed");
  // ffmpeg reads the pipe as its stdin (posix_spawn: safe with the renderer's threads)
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  pid_t pid = -1;
  const int err = posix_spawnp(&pid, "ffmpeg", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) {
    close(fds[0]);
    close(fds[1]);
    throw std::runtime_error("video encoder: cannot start ffmpeg (is it on PATH?)");
  }
  close(fds[0]);
  fd_ = fds[1];
  pid_ = pid;
}

VideoEncoder::~VideoEncoder() { finish(); }

EncodeStatus VideoEncoder::write(const std::uint8_t* rgb) {
  if (done_) return EncodeStatus::finished;
  if (fd_ < 0) return EncodeStatus::pipe_closed;
  // block SIGPIPE in this thread: a dead ffmpeg gives EPIPE, not process termination
  sigset_t pipe_set, old_set;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old_set);
  const std::size_t bytes = 3 * static_cast<std::size_t>(width_) * height_;
  std::size_t sent = 0;
  bool broken = false;
  while (sent < bytes) {
    const ssize_t n = ::write(fd_, rgb + sent, bytes - sent);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      broken = true;
      break;
    }
    sent += static_cast<std::size_t>(n);
  }
  if (broken) {
    // consume the pending SIGPIPE before restoring the mask
    const timespec zero{0, 0};
    sigtimedwait(&pipe_set, nullptr, &zero);
    close(fd_);
    fd_ = -1;
  }
  pthread_sigmask(SIG_SETMASK, &old_set, nullptr);
  if (broken) return EncodeStatus::pipe_closed;
  ++frames_;
  return EncodeStatus::ok;
}

int VideoEncoder::finish() {
  if (done_) return status_;
  done_ = true;
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
  int wstatus = 0;
  while (waitpid(pid_, &wstatus, 0) < 0 && errno == EINTR) {
  }
  status_ = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
  return status_;
}

}  // namespace cablesim::render
