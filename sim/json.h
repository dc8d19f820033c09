// a small JSON writer for run summaries (objects, numbers, strings).
#pragma once

#include <string>

namespace cablesim::sim {

class Json {
 public:
  Json& begin(const std::string& key = "");   // open an object (keyed inside an object)
  Json& end();                                // close it
  Json& num(const std::string& key, double v);  // non-finite numbers become null
  Json& str(const std::string& key, const std::string& v);
  Json& boolean(const std::string& key, bool v);
  const std::string& text() const { return out_; }

 private:
  void key(const std::string& k);
  std::string out_;
  bool first_ = true;
  int depth_ = 0;
};

// write a file atomically (PATH.tmp created as output_file.h does, every
// write checked, then renamed over path, a symlink there replaced, not
// followed); throws std::runtime_error naming the file and the reason
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace cablesim::sim
