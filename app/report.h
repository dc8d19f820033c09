// cablesim report: a campaign folder's report as one HTML file (render/report.py draws it),
// and what a campaign folder remembers of the command that made it.
#pragma once

#include <string>
#include <vector>

#include "campaign/spec.h"

namespace cablesim::app {

// the usage line and help of cablesim report (app/commands.cc lists it)
extern const char* const kReportUsage;
extern const char* const kReportHelp;
int cmd_report(const std::vector<std::string>& args);

// writes DIR/source.json: the campaign file (absolute) and its --set overrides, so that the
// report can name the command that replays a run
void write_campaign_source(const std::string& dir, const std::string& file, const std::vector<std::string>& sets);

// the campaign of DIR/source.json; throws std::runtime_error when DIR has none
campaign::Campaign campaign_from_source(const std::string& dir);

// prints where DIR's report is, or the command that makes it
void print_report_hint(const std::string& dir);

}  // namespace cablesim::app
