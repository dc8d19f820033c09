#include "sim/output_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace cablesim::sim {

namespace {
constexpr size_t kBufferBytes = 64 * 1024;
}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)), buf_(kBufferBytes) {
  // a symlink or an older file in the way is removed, not followed
  if (unlink(path_.c_str()) != 0 && errno != ENOENT) {
    throw std::runtime_error("cannot create " + path_ + ": " + std::strerror(errno));
  }
  fd_ = open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot create " + path_ + ": " + std::strerror(errno));
}

// a file not closed (a run ended by an exception) keeps what it was given
OutputFile::~OutputFile() {
  if (fd_ >= 0 && !error_) flush();
  if (fd_ >= 0) ::close(fd_);
}

bool OutputFile::write_all(const char* data, size_t n) {
  size_t done = 0;
  while (done < n) {
    const ssize_t w = write(fd_, data + done, n - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      error_ = w < 0 ? errno : ENOSPC;
      // back to the last whole append: no partial row stays behind
      const int cut = ftruncate(fd_, size_);
      (void)cut;
      return false;
    }
    done += static_cast<size_t>(w);
  }
  size_ += static_cast<off_t>(n);
  return true;
}

bool OutputFile::flush() {
  const size_t n = used_;
  used_ = 0;
  return n == 0 || write_all(buf_.data(), n);
}

bool OutputFile::append(const char* data, size_t n) {
  if (error_ || fd_ < 0) return false;
  if (used_ + n > buf_.size() && !flush()) return false;
  // an append larger than the buffer goes out at once
  if (n > buf_.size()) return write_all(data, n);
  std::memcpy(buf_.data() + used_, data, n);
  used_ += n;
  return true;
}

bool OutputFile::close() {
  if (fd_ >= 0 && !error_) flush();
  if (fd_ >= 0) {
    if (::close(fd_) != 0 && !error_) error_ = errno;
    fd_ = -1;
  }
  return !error_;
}

std::string OutputFile::message() const {
  return "cannot write " + path_ + ": " + std::strerror(error_ ? error_ : EIO);
}

}  // namespace cablesim::sim
