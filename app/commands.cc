#include "app/commands.h"

#include <algorithm>
#include <cstdio>

namespace cablesim::app {

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {
      {"run", "FILE [--out DIR] [--set key.path=value ...] [--no-video] [--plot] [--small-pages]", cmd_run},
      {"check", "FILE [--set key.path=value ...]", cmd_check},
      {"render", "RUN_DIR [--width W] [--height H] [--fps F] [--camera follow|fixed|top|side] [--out FILE]", cmd_render},
      {"plot", "RUN_DIR... [--solve-time FILE.png] | --bench BENCH.csv OUT.png", cmd_plot},
      {"campaign", "FILE [--out DIR] [--jobs N] [--shard K/N] [--keep-logs] [--set key.path=value ...]"
                   " | merge FILE --out DIR SHARD_DIR... | replay FILE --run K [--out DIR] [--no-video]", cmd_campaign},
      {"falsify", "FILE [--out DIR] [--jobs N] [--set key.path=value ...]", cmd_falsify},
      {"keys", "[--update FILE.md]", cmd_keys},
  };
  return all;
}

bool parse_common(const std::vector<std::string>& args, const std::vector<std::string>& known_flags,
                  CommonArgs& a) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& s = args[i];
    if ((s == "--out" || s == "--set") && i + 1 < args.size()) {
      (s == "--out" ? a.out : a.sets.emplace_back()) = args[++i];
    } else if (s.rfind("--set=", 0) == 0) {
      a.sets.push_back(s.substr(6));
    } else if (s.rfind("--out=", 0) == 0) {
      a.out = s.substr(6);
    } else if (std::find(known_flags.begin(), known_flags.end(), s) != known_flags.end()) {
      a.flags.push_back(s);
    } else if (!s.empty() && s[0] != '-' && a.file.empty()) {
      a.file = s;
    } else {
      std::fprintf(stderr, "cablesim: unexpected argument '%s'\n", s.c_str());
      return false;
    }
  }
  if (a.file.empty()) std::fprintf(stderr, "cablesim: missing FILE\n");
  return !a.file.empty();
}

}  // namespace cablesim::app
