// a run folder that never mixes two runs: a run writes into a fresh
// temporary folder beside its folder (.NAME.partial-XXXXXX, made by mkdtemp)
// and publish() moves the files into place, after removing every file an
// older run left there (kRunFiles); a run that fails before publishing
// leaves the folder as it was, or, published on failure, only its own files.
#pragma once

#include <filesystem>

namespace cablesim::sim {

// the files (and folders) of a run folder that an older run may have left:
// the runner's outputs, the video and the plots of cablesim run
inline constexpr const char* kRunFiles[] = {"scenario.yaml", "model.xml",     "log.csv",   "qpos.csv",
                                           "nmpc.csv",      "prediction.csv", "summary.json", "summary.json.tmp",
                                           "video.mp4",     "plots"};

class RunFolder {
 public:
  // creates out's parent folders and the temporary folder (throws std::runtime_error)
  explicit RunFolder(const std::filesystem::path& out);
  // removes the temporary folder with whatever was not published
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  // where the run writes
  const std::filesystem::path& dir() const { return tmp_; }
  // creates out if missing, removes an older run's files from it, then moves
  // every file of dir() into it, summary.json last (throws std::runtime_error)
  void publish();
  // publish() on the way out of a failure, where its own failure is not
  // reported (the run's is)
  void try_publish() noexcept;
  // f() (the run), then publish(); where f throws, what it wrote is
  // published all the same (try_publish) and its exception passed on.
  // returns what f returns
  template <class F>
  auto publish_after(F&& f) {
    try {
      auto r = f();
      publish();
      return r;
    } catch (...) {
      try_publish();
      throw;
    }
  }

 private:
  std::filesystem::path out_, tmp_;
};

}  // namespace cablesim::sim
