// cablesim campaign submit FILE --slurm ... and cablesim campaign status DIR
// (docs/campaign.md, "Clusters"); app/cmd_campaign.cc dispatches to them.
#pragma once

#include <string>
#include <vector>

namespace cablesim::app {

int campaign_submit(const std::vector<std::string>& args);
int campaign_status(const std::vector<std::string>& args);

}  // namespace cablesim::app
