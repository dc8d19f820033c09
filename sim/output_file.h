// a file of a run's output, created safely and written with every result
// checked: the file is created new (an older file or a symlink at its path is
// removed first, never followed: O_CREAT | O_EXCL | O_NOFOLLOW), appends are
// gathered in a buffer allocated with the file and written in whole appends
// (one write for many rows), a failed write leaves the file at its last whole
// append, and the first failure is kept (its errno) for the caller to report.
// appending never allocates.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <string>
#include <vector>

namespace cablesim::sim {

class OutputFile {
 public:
  // creates path (throws std::runtime_error "cannot create PATH: REASON")
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // appends the n bytes of data whole (to the buffer, written when it is
  // full); false after any failure, which cuts the file back to its last
  // whole append and drops everything after it
  bool append(const char* data, size_t n);
  // writes what the buffer holds and closes the file; false after any
  // failure (closing included)
  bool close();

  bool failed() const { return error_ != 0; }
  int error() const { return error_; }  // errno of the first failure, 0 if none
  const std::string& path() const { return path_; }
  // "cannot write PATH: REASON" (allocates: for the end of a run)
  std::string message() const;

 private:
  // writes n bytes whole, or cuts the file back to size_ and keeps the failure
  bool write_all(const char* data, size_t n);
  // writes the buffer's appends
  bool flush();

  std::string path_;
  int fd_ = -1;
  off_t size_ = 0;  // bytes written, all of them whole appends
  int error_ = 0;
  std::vector<char> buf_;  // appends not yet written
  size_t used_ = 0;
};

}  // namespace cablesim::sim
