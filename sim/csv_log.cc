#include "sim/csv_log.h"

#include <cstdio>
#include <stdexcept>

namespace cablesim::sim {

CsvLog::CsvLog(const std::string& path, const std::vector<std::string>& columns)
    : file_(path), n_(columns.size()), buf_(32 * columns.size() + 64), values_(columns.size()) {
  std::string header;
  for (size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  header += '\n';
  if (!file_.append(header.data(), header.size())) throw std::runtime_error(file_.message());
}

void CsvLog::row(const double* values, size_t count) {
  // %.9g keeps doubles readable and identical between identical runs
  size_t pos = 0;
  for (size_t i = 0; i < count && i < n_; ++i) {
    const int w = std::snprintf(buf_.data() + pos, buf_.size() - pos, i ? ",%.9g" : "%.9g", values[i]);
    if (w > 0) pos += static_cast<size_t>(w);
  }
  buf_[pos++] = '\n';
  file_.append(buf_.data(), pos);
}

}  // namespace cablesim::sim
