#include "sim/json.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "sim/output_file.h"

namespace cablesim::sim {

namespace {

std::string quote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    if (c == '\n') {
      q += "\\n";
      continue;
    }
    q += c;
  }
  return q + "\"";
}

}  // namespace

void Json::key(const std::string& k) {
  if (!first_) out_ += ",";
  out_ += "\n" + std::string(2 * depth_, ' ');
  if (!k.empty()) out_ += quote(k) + ": ";
  first_ = false;
}

Json& Json::begin(const std::string& k) {
  if (depth_ > 0) key(k);
  out_ += "{";
  ++depth_;
  first_ = true;
  return *this;
}

Json& Json::end() {
  --depth_;
  out_ += "\n" + std::string(2 * depth_, ' ') + "}";
  first_ = false;
  if (depth_ == 0) out_ += "\n";
  return *this;
}

Json& Json::num(const std::string& k, double v) {
  key(k);
  if (!std::isfinite(v)) {
    out_ += "null";
  } else {
    char b[64];
    std::snprintf(b, sizeof(b), "%.10g", v);
    out_ += b;
  }
  return *this;
}

Json& Json::str(const std::string& k, const std::string& v) {
  key(k);
  out_ += quote(v);
  return *this;
}

Json& Json::boolean(const std::string& k, bool v) {
  key(k);
  out_ += v ? "true" : "false";
  return *this;
}

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  OutputFile f(tmp);
  if (!f.append(content.data(), content.size()) || !f.close()) {
    const std::string why = f.message();
    std::remove(tmp.c_str());
    throw std::runtime_error(why);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + why);
  }
}

}  // namespace cablesim::sim
