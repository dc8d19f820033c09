// cablesim: the command line tool (see app/commands.h for the subcommands).
#include <mujoco/mujoco.h>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "app/commands.h"
#include "scenarios/scenario.h"
#ifdef CABLESIM_WITH_PYTHON
#include "pyctl/embed.h"
#endif

#ifndef CABLESIM_VERSION
#error "CABLESIM_VERSION (the project version) must be defined by the build"
#endif

namespace {

int usage() {
  std::fprintf(stderr, "usage:\n");
  for (const auto& c : cablesim::app::commands()) std::fprintf(stderr, "  cablesim %s %s\n", c.name, c.usage);
  std::fprintf(stderr, "  cablesim --version\n  cablesim SUBCOMMAND --help\n");
  return 2;
}

// the header's version (mjVERSION_HEADER, e.g. 222) as "2.2.2"
std::string mujoco_header_version() {
  const int v = mjVERSION_HEADER;
  return std::to_string(v / 100) + "." + std::to_string(v / 10 % 10) + "." + std::to_string(v % 10);
}

int version() {
  std::printf("cablesim %s\nMuJoCo %s (library), built with the headers of %s\n", CABLESIM_VERSION,
              mj_versionString(), mujoco_header_version().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
#ifdef CABLESIM_WITH_PYTHON
  cablesim::pyctl::enable_embedded_python();
#endif
  if (argc < 2) return usage();
  const std::string name = argv[1];
  if (name == "-h" || name == "--help" || name == "help") {
    usage();
    return 0;
  }
  if (name == "--version" || name == "-V") return version();
  const std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& c : cablesim::app::commands()) {
    if (name != c.name) continue;
    if (cablesim::app::wants_help(args)) {
      cablesim::app::print_help(c);
      return 0;
    }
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
