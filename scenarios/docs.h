// the key tables of docs/scenario.md, generated from the one description of
// every section (describe.h), so that the docs cannot drift from the loader.
#pragma once

#include <string>
#include <vector>

namespace cablesim::scenario {

// the sections with a generated table: "physics", "load", "nmpc.solver", ...
const std::vector<std::string>& described_sections();
// the markdown table of a section (key, unit, default, range, meaning); empty
// for a section without one
std::string key_table(const std::string& section);
// markdown with every block between "<!-- keys SECTION -->" and
// "<!-- /keys -->" replaced by the section's table; the first unknown
// section name, if any, in *unknown
std::string update_key_tables(const std::string& markdown, std::string* unknown = nullptr);

}  // namespace cablesim::scenario
