// an append-only CSV time series: the header is written once, every row is
// formatted into a preallocated buffer (no allocation per row) and flushed so
// that an interrupted run leaves a readable file.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace cablesim::sim {

class CsvLog {
 public:
  // throws std::runtime_error if the file cannot be created
  CsvLog(const std::string& path, const std::vector<std::string>& columns);
  ~CsvLog();
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  // values.size() must equal the number of columns
  void row(const double* values, size_t count);
  void flush();
  size_t columns() const { return n_; }

 private:
  FILE* f_ = nullptr;
  size_t n_ = 0;
  std::vector<char> buf_;
};

}  // namespace cablesim::sim
