#include "render/csv.h"

#include <cerrno>
#include <cstdlib>

namespace cablesim::render {

CsvReader::CsvReader(const std::string& path) : file_(std::fopen(path.c_str(), "r")) {
  if (!file_ || !read_line()) return;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = buf_.find(',', start);
    header_.push_back(buf_.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
}

CsvReader::~CsvReader() {
  if (file_) std::fclose(file_);
}

int CsvReader::column(const std::string& name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return static_cast<int>(i);
  return -1;
}

// one line without its end-of-line characters; false at the end of the file
bool CsvReader::read_line() {
  buf_.clear();
  int c;
  while ((c = std::fgetc(file_)) != EOF && c != '\n') buf_.push_back(static_cast<char>(c));
  if (c == EOF && buf_.empty()) return false;
  while (!buf_.empty() && (buf_.back() == '\r' || buf_.back() == ' ')) buf_.pop_back();
  ++line_;
  return true;
}

bool CsvReader::next(std::vector<double>& row) {
  if (!ok() || !error_.empty()) return false;
  do {
    if (!read_line()) return false;
  } while (buf_.empty());
  row.resize(header_.size());
  const char* p = buf_.c_str();
  for (std::size_t i = 0; i < header_.size(); ++i) {
    char* end = nullptr;
    errno = 0;
    row[i] = std::strtod(p, &end);
    const bool last = i + 1 == header_.size();
    if (end == p || (last ? *end != '\0' : *end != ',')) {
      error_ = "line " + std::to_string(line_) + ": expected " +
               std::to_string(header_.size()) + " numbers";
      return false;
    }
    p = end + 1;
  }
  return true;
}

}  // namespace cablesim::render
