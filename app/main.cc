// cablesim: the command line tool (see app/commands.h for the subcommands).
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "app/commands.h"
#include "scenarios/scenario.h"

namespace {

int usage() {
  std::fprintf(stderr, "usage:\n");
  for (const auto& c : cablesim::app::commands()) std::fprintf(stderr, "  cablesim %s %s\n", c.name, c.usage);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string name = argv[1];
  if (name == "-h" || name == "--help" || name == "help") {
    usage();
    return 0;
  }
  const std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& c : cablesim::app::commands()) {
    if (name != c.name) continue;
    try {
      return c.main(args);
    } catch (const cablesim::scenario::ScenarioError& e) {
      std::fprintf(stderr, "cablesim: error: %s\n", e.what());
      return 3;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cablesim: error: %s\n", e.what());
      return 4;
    }
  }
  std::fprintf(stderr, "cablesim: unknown command '%s'\n", name.c_str());
  return usage();
}
