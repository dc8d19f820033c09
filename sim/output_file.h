// a file of a run's output, created safely and written with every result
// checked: the file is created new (an older file or a symlink at its path is
// removed first, never followed: O_CREAT | O_EXCL | O_NOFOLLOW), every
// append is whole or not at all, and the first failure is kept (its errno)
// for the caller to report. appending never allocates.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <string>

namespace cablesim::sim {

class OutputFile {
 public:
  // creates path (throws std::runtime_error "cannot create PATH: REASON")
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // appends the n bytes of data whole: on a failure the file is cut back to
  // its length before the call and the failure kept; false after any failure
  bool append(const char* data, size_t n);
  // closes the file; false after any failure (closing included)
  bool close();

  bool failed() const { return error_ != 0; }
  int error() const { return error_; }  // errno of the first failure, 0 if none
  const std::string& path() const { return path_; }
  // "cannot write PATH: REASON" (allocates: for the end of a run)
  std::string message() const;

 private:
  std::string path_;
  int fd_ = -1;
  off_t size_ = 0;  // bytes of whole appends
  int error_ = 0;
};

}  // namespace cablesim::sim
