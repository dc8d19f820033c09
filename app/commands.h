// the subcommands of cablesim; each returns the process exit status.
// exit codes: 0 ok, 1 the run did not end ok (io_error included; a campaign:
// runs without a record), 2 bad usage, 3 bad scenario, 4 other error (e.g. a
// file that cannot be written before or after the run), 130 interrupted.
#pragma once

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "render/video_options.h"

namespace cablesim::app {

struct Command {
  const char* name;
  const char* usage;  // one line: arguments and options
  const char* help;   // what it does and every option, one per line (for --help)
  int (*main)(const std::vector<std::string>& args);  // args after the subcommand
};

// every subcommand, for dispatch and help
const std::vector<Command>& commands();

// true if args hold -h or --help (then the subcommand prints its help and exits 0)
bool wants_help(const std::vector<std::string>& args);
// prints "usage: cablesim NAME USAGE" and the command's help to stdout
void print_help(const Command& c);

// shared parsing: FILE or RUN_DIR, --out DIR, --set k=v (repeatable), and
// flags; returns false and prints a message on bad usage
struct CommonArgs {
  std::string file, out;
  std::vector<std::string> sets;
  std::vector<std::string> flags;  // other --options, verbatim
};
bool parse_common(const std::vector<std::string>& args, const std::vector<std::string>& known_flags,
                  CommonArgs& out);
// removes "--name VALUE" or "--name=VALUE" from args into value; false (and
// a message) if the value is missing
bool take_value(std::vector<std::string>& args, const std::string& name, std::optional<std::string>& value);
// from now on Ctrl-C and SIGTERM set the returned flag (runs poll it and end
// interrupted, keeping what they wrote)
const std::atomic<bool>* stop_on_signals();

int cmd_run(const std::vector<std::string>& args);
int cmd_check(const std::vector<std::string>& args);
int cmd_render(const std::vector<std::string>& args);
int cmd_plot(const std::vector<std::string>& args);
// campaigns (FILE, merge, replay) and falsification: app/cmd_campaign.cc
int cmd_campaign(const std::vector<std::string>& args);
int cmd_falsify(const std::vector<std::string>& args);
// back-offs calibrated by campaigns: app/cmd_calibrate.cc
int cmd_calibrate(const std::vector<std::string>& args);
// the key tables of the scenario format (docs/scenario.md), or their update in a file
int cmd_keys(const std::vector<std::string>& args);

// renders run_dir's video (output empty: run_dir/video.mp4); 0 on success
int render_video(const std::string& run_dir, const render::VideoOptions& opt, const std::string& output);

}  // namespace cablesim::app
