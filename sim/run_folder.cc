#include "sim/run_folder.h"

#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace cablesim::sim {

namespace fs = std::filesystem;

namespace {

// moves from into to (replacing a file or symlink there, never following it)
void move(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) throw std::runtime_error("cannot move " + from.string() + " to " + to.string() + ": " + ec.message());
}

}  // namespace

RunFolder::RunFolder(const fs::path& out) : out_(out) {
  const fs::path parent = out_.has_parent_path() ? out_.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error("cannot create " + parent.string() + ": " + ec.message());
  std::string name = out_.filename().string();
  if (name.empty() || name == "." || name == "..") name = "run";
  std::string templ = (parent / ("." + name + ".partial-XXXXXX")).string();
  if (!mkdtemp(templ.data())) {
    throw std::runtime_error("cannot create a temporary folder beside " + out_.string() + ": " + std::strerror(errno));
  }
  tmp_ = templ;
}

RunFolder::~RunFolder() {
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

void RunFolder::publish() {
  std::error_code ec;
  fs::create_directories(out_, ec);
  if (ec) throw std::runtime_error("cannot create " + out_.string() + ": " + ec.message());
  // the older run's summary goes first, so that no summary speaks for a mix
  for (const char* f : kRunFiles) {
    fs::remove_all(out_ / f, ec);
    if (ec) throw std::runtime_error("cannot remove " + (out_ / f).string() + ": " + ec.message());
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(tmp_)) files.push_back(e.path().filename());
  for (const auto& f : files) {
    if (f != "summary.json") move(tmp_ / f, out_ / f);
  }
  if (fs::exists(tmp_ / "summary.json")) move(tmp_ / "summary.json", out_ / "summary.json");
}

void RunFolder::try_publish() noexcept {
  try {
    publish();
  } catch (const std::exception&) {
  }
}

}  // namespace cablesim::sim
