// cablesim keys: the key tables of the scenario format, from the one
// description of every section (scenarios/describe.h).
#include <cstdio>
#include <fstream>
#include <sstream>

#include "app/commands.h"
#include "scenarios/docs.h"

namespace cablesim::app {

int cmd_keys(const std::vector<std::string>& args) {
  if (args.empty()) {
    for (const auto& section : scenario::described_sections()) {
      std::printf("## %s\n\n%s\n", section.c_str(), scenario::key_table(section).c_str());
    }
    return 0;
  }
  if (args.size() != 2 || args[0] != "--update") {
    std::fprintf(stderr, "usage: cablesim keys [--update FILE.md]\n");
    return 2;
  }
  // rewrite the tables between "<!-- keys SECTION -->" and "<!-- /keys -->"
  const std::string& path = args[1];
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "cablesim: error: cannot read %s\n", path.c_str());
    return 4;
  }
  std::stringstream text;
  text << in.rdbuf();
  std::string unknown;
  const std::string updated = scenario::update_key_tables(text.str(), &unknown);
  if (!unknown.empty()) {
    std::fprintf(stderr, "cablesim: error: %s: no section '%s' has a key table\n", path.c_str(), unknown.c_str());
    return 4;
  }
  std::ofstream out(path);
  out << updated;
  out.flush();
  if (!out) {
    std::fprintf(stderr, "cablesim: error: cannot write %s\n", path.c_str());
    return 4;
  }
  return 0;
}

}  // namespace cablesim::app
