// an append-only CSV time series: the header is written once, every row is
// formatted into a preallocated buffer (no allocation per row) and flushed so
// that an interrupted run leaves a readable file.
//
// a row description names and fills the columns together: describe(out)
// calls out(name, value) once per column, in order, where name is a callable
// returning the column's name. the header is made from it (csv_columns, the
// names built at configuration) and so is every row (CsvLog::write, the names
// never built), so the columns and the values cannot disagree.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace cablesim::sim {

// the column names of a row description
template <class Describe>
std::vector<std::string> csv_columns(const Describe& describe) {
  std::vector<std::string> names;
  auto out = [&](const auto& name, double) { names.emplace_back(name()); };
  describe(out);
  return names;
}

class CsvLog {
 public:
  // throws std::runtime_error if the file cannot be created
  CsvLog(const std::string& path, const std::vector<std::string>& columns);
  ~CsvLog();
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  // one row of the description the columns were made from
  template <class Describe>
  void write(const Describe& describe) {
    size_t k = 0;
    auto out = [&](const auto&, double v) {
      if (k < n_) values_[k++] = v;
    };
    describe(out);
    row(values_.data(), k);
  }
  void flush();

 private:
  // the first count values (at most the number of columns) as a row
  void row(const double* values, size_t count);
  FILE* f_ = nullptr;
  size_t n_ = 0;
  std::vector<char> buf_;
  std::vector<double> values_;  // the row write() fills
};

}  // namespace cablesim::sim
