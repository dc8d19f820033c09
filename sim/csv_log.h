// an append-only CSV time series: the header is written once, every row is
// formatted into a preallocated buffer (no allocation per row) and written
// whole with one checked write, so that an interrupted run leaves a readable
// file and a failed write (full disk, file size limit) leaves no partial row:
// the first failure is kept (failed(), file()) and the rows after it dropped.
//
// a row description names and fills the columns together: describe(out)
// calls out(name, value) once per column, in order, where name is a callable
// returning the column's name. the header is made from it (csv_columns, the
// names built at configuration) and so is every row (CsvLog::write, the names
// never built), so the columns and the values cannot disagree.
#pragma once

#include <string>
#include <vector>

#include "sim/output_file.h"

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
  // creates the file (output_file.h) with its header; throws
  // std::runtime_error if it cannot be created or written
  CsvLog(const std::string& path, const std::vector<std::string>& columns);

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
  // closes the file (at the end of the run); false after any failure
  bool close() { return file_.close(); }
  bool failed() const { return file_.failed(); }
  const OutputFile& file() const { return file_; }

 private:
  // the first count values (at most the number of columns) as a row
  void row(const double* values, size_t count);
  OutputFile file_;
  size_t n_ = 0;
  std::vector<char> buf_;
  std::vector<double> values_;  // the row write() fills
};

}  // namespace cablesim::sim
