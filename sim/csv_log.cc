#include "sim/csv_log.h"

#include <stdexcept>

namespace cablesim::sim {

CsvLog::CsvLog(const std::string& path, const std::vector<std::string>& columns)
    : n_(columns.size()), buf_(32 * columns.size() + 64), values_(columns.size()) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error("cannot create " + path);
  for (size_t i = 0; i < columns.size(); ++i) std::fprintf(f_, i ? ",%s" : "%s", columns[i].c_str());
  std::fputc('\n', f_);
  std::fflush(f_);
}

CsvLog::~CsvLog() {
  if (f_) std::fclose(f_);
}

void CsvLog::row(const double* values, size_t count) {
  // %.9g keeps doubles readable and identical between identical runs
  size_t pos = 0;
  for (size_t i = 0; i < count && i < n_; ++i) {
    const int w = std::snprintf(buf_.data() + pos, buf_.size() - pos, i ? ",%.9g" : "%.9g", values[i]);
    if (w > 0) pos += static_cast<size_t>(w);
  }
  buf_[pos++] = '\n';
  std::fwrite(buf_.data(), 1, pos, f_);
}

void CsvLog::flush() { std::fflush(f_); }

}  // namespace cablesim::sim
