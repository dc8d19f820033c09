// a small reader of numeric CSV logs: one header row of names, then rows of numbers.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace cablesim::render {

class CsvReader {
 public:
  // opens path and reads its header; ok() is false if the file cannot be read
  explicit CsvReader(const std::string& path);
  ~CsvReader();
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;

  bool ok() const { return file_ != nullptr && !header_.empty(); }
  const std::vector<std::string>& header() const { return header_; }
  // index of a column, -1 if absent
  int column(const std::string& name) const;
  // next row into row (resized to the header's width); false at the end of the file.
  // a row of the wrong width or with a non-number sets error() and returns false.
  bool next(std::vector<double>& row);
  const std::string& error() const { return error_; }

 private:
  bool read_line();
  std::FILE* file_ = nullptr;
  std::string buf_;
  std::vector<std::string> header_;
  std::string error_;
  long line_ = 0;
};

}  // namespace cablesim::render
