// cablesim report CAMPAIGN_DIR [--out FILE] [--worst N] [--videos K] (docs/campaign.md).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "app/commands.h"
#include "app/report.h"
#include "campaign/executor.h"
#include "campaign/json_value.h"
#include "campaign/spec.h"
#include "render/plots.h"
#include "sim/json.h"

namespace cablesim::app {

const char* const kReportUsage = "CAMPAIGN_DIR [--out FILE.html] [--worst N] [--videos K]";
const char* const kReportHelp =
    "Writes the report of a campaign folder (or a falsify folder) as one self-contained HTML file:\n"
    "parameters, violation rates with Wilson intervals, histograms, margin against each parameter,\n"
    "the worst runs with their replay commands, the falsifier's result, solve time and fallbacks.\n"
    "  --out FILE.html        the report (default CAMPAIGN_DIR/report.html)\n"
    "  --worst N              the worst runs listed (default 10)\n"
    "  --videos K             replays the K worst runs and renders their videos beside the report\n";

namespace {

namespace fs = std::filesystem;
using namespace cablesim::campaign;

// a JSON string literal
std::string quote(const std::string& s) {
  std::string q = "\"";
  for (unsigned char ch : s) {
    if (ch == '"' || ch == '\\') q += std::string("\\") + static_cast<char>(ch);
    else if (ch < 0x20) {
      char b[8];
      std::snprintf(b, sizeof(b), "\\u%04x", ch);
      q += b;
    } else q += static_cast<char>(ch);
  }
  return q + "\"";
}

std::string list(const std::vector<std::string>& items) {
  std::string s = "[";
  for (size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
  return s + "]";
}

struct Source {
  std::string file;
  std::vector<std::string> sets;
};

// the campaign file and --set values that DIR/source.json names (none without one)
std::optional<Source> read_source(const fs::path& dir) {
  const fs::path f = dir / "source.json";
  if (!fs::exists(f)) return std::nullopt;
  const JsonValue j = read_json_file(f.string());
  const JsonValue* file = j.find("file");
  const JsonValue* sets = j.find("sets");
  if (!file || file->type != JsonValue::Type::string) throw std::runtime_error(f.string() + ": no campaign file");
  Source src{file->string, {}};
  for (const auto& v : sets ? sets->items : std::vector<JsonValue>{}) src.sets.push_back(v.string);
  return src;
}

// the campaign file of a folder, when DIR/source.json names one whose fingerprint is the folder's
std::optional<Campaign> campaign_of(const fs::path& dir, const std::string& fingerprint, Source& src) {
  const std::optional<Source> named = read_source(dir);
  if (!named || !fs::exists(named->file)) return std::nullopt;
  src = *named;
  Campaign c = load_campaign(src.file, src.sets);
  if (c.fingerprint() != fingerprint) {
    std::fprintf(stderr, "cablesim: %s has changed since the campaign ran: replays name the runs' own files\n",
                 src.file.c_str());
    return std::nullopt;
  }
  return c;
}

std::string distribution_text(const Parameter& p) {
  std::string s;
  switch (p.dist) {
    case Distribution::uniform: s = "uniform [" + format_number(p.lo) + ", " + format_number(p.hi) + "]"; break;
    case Distribution::normal:
      s = "normal (" + format_number(p.mean) + ", " + format_number(p.stddev) + ")";
      if (std::isfinite(p.lo) || std::isfinite(p.hi)) s += " within [" + format_number(p.lo) + ", " + format_number(p.hi) + "]";
      break;
    case Distribution::choice:
    case Distribution::grid: {
      s = p.dist == Distribution::grid ? "grid " : "choice ";
      for (size_t i = 0; i < p.values.size() && i < 8; ++i) s += (i ? ", " : "") + p.values[i];
      if (p.values.size() > 8) s += ", ... (" + std::to_string(p.values.size()) + ")";
      if (!p.weights.empty()) {
        s += ", weights";
        for (double w : p.weights) s += " " + format_number(w);
      }
      break;
    }
  }
  if (p.relative) s += ", relative to " + format_number(p.base);
  return s;
}

// runs ordered worst first: by margin (a run that did not end ok counts as the failure margin)
std::vector<int> worst_runs(const std::vector<RunRecord>& rs, const MarginSpec& m, size_t n) {
  std::vector<std::pair<double, int>> order;
  for (const auto& r : rs) {
    const double v = r.metric(m.metric);
    const double margin = m.form == MarginSpec::Form::margin     ? v
                          : m.form == MarginSpec::Form::at_least ? (v - m.bound) / m.scale
                                                                 : (m.bound - v) / m.scale;
    const bool ok = r.status == "ok" && std::isfinite(margin);
    order.emplace_back(ok ? margin : std::isfinite(margin) ? std::min(margin, m.failure) : m.failure, r.run);
  }
  std::sort(order.begin(), order.end());
  std::vector<int> out;
  for (size_t i = 0; i < order.size() && i < n; ++i) out.push_back(order[i].second);
  return out;
}

// runs args (argv[0] first) with stdout and stderr into log; its exit status, -1 if it did not start
int spawn_logged(std::vector<std::string> args, const std::string& log) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// the command that replays run k
std::vector<std::string> replay_args(const std::optional<Campaign>& c, const Source& src, const fs::path& dir, int k) {
  if (!c) return {"run", fs::absolute(fs::path(run_dir(dir.string(), k)) / "run.yaml").string()};
  std::vector<std::string> a = {"campaign", "replay", src.file, "--run", std::to_string(k)};
  for (const auto& s : src.sets) {
    a.push_back("--set");
    a.push_back(s);
  }
  return a;
}

std::string shell_line(const std::vector<std::string>& args) {
  std::string s = "cablesim";
  for (const auto& a : args) {
    const bool plain = a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=+,:[]") ==
                       std::string::npos;
    s += " " + (plain ? a : "'" + a + "'");
  }
  return s;
}

// replays run k into video_dir/run-k and renders its video there; the video's path, empty on failure
std::string render_run(const std::vector<std::string>& replay, const fs::path& video_dir, int k) {
  const fs::path d = video_dir / ("run-" + std::to_string(k));
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string log = (d / "replay.log").string();
  std::vector<std::string> args = {self_executable()};
  args.insert(args.end(), replay.begin(), replay.end());
  args.insert(args.end(), {"--out", d.string()});
  if (spawn_logged(args, log) < 0) return "";
  if (!fs::exists(d / "video.mp4") && fs::exists(d / "qpos.csv")) {
    spawn_logged({self_executable(), "render", d.string()}, log);
  }
  if (!fs::exists(d / "video.mp4")) {
    std::fprintf(stderr, "cablesim: run %d: no video (see %s)\n", k, log.c_str());
    return "";
  }
  return (d / "video.mp4").string();
}

struct Inputs {
  fs::path dir;          // the campaign folder
  fs::path falsify;      // a falsify.json, or empty
  fs::path out;          // the report
  size_t worst = 10, videos = 0;
};

// the extras report.py takes (render/report.py): distributions, worst runs, replays, videos
std::string extras(const Inputs& in, const std::optional<Campaign>& c, const Source& src,
                   const std::vector<RunRecord>& records) {
  std::vector<std::string> params, worst, replays, videos;
  if (c) {
    for (const auto& p : c->parameters) {
      params.push_back("{\"key\": " + quote(p.key) + ", \"distribution\": " + quote(distribution_text(p)) + "}");
    }
  }
  const std::vector<int> order = worst_runs(records, c ? c->margin : MarginSpec{}, std::max(in.worst, in.videos));
  const fs::path video_dir = in.out.parent_path() / (in.out.stem().string() + "_videos");
  for (size_t i = 0; i < order.size(); ++i) {
    const int k = order[i];
    const std::vector<std::string> replay = replay_args(c, src, in.dir, k);
    worst.push_back(std::to_string(k));
    replays.push_back(quote(std::to_string(k)) + ": " + quote(shell_line(replay)));
    if (i >= in.videos) continue;
    std::fprintf(stderr, "report: rendering run %d (%zu of %zu)\n", k, i + 1, std::min(in.videos, order.size()));
    const std::string v = render_run(replay, video_dir, k);
    if (!v.empty()) videos.push_back(quote(std::to_string(k)) + ": " + quote(fs::relative(v, in.out.parent_path()).string()));
  }
  std::vector<std::string> sets;
  for (const auto& s : src.sets) sets.push_back(quote(s));
  std::string j = "{\"campaign_file\": " + quote(src.file) + ", \"sets\": " + list(sets);
  j += ", \"parameters\": " + list(params) + ", \"worst\": " + list(worst);
  j += ", \"replay\": {" + list(replays).substr(1, std::string::npos);
  j.back() = '}';
  j += ", \"videos\": {" + list(videos).substr(1);
  j.back() = '}';
  return j + ", \"falsify\": " + quote(in.falsify.string()) + "}\n";
}

// a falsify folder's report is that of its random sample, with its falsify.json
bool resolve(Inputs& in) {
  if (fs::exists(in.dir / "falsify.json") && fs::exists(in.dir / "random" / "campaign.json")) {
    in.falsify = in.dir / "falsify.json";
    in.dir = in.dir / "random";
  } else {
    fs::path sibling = in.dir.lexically_normal();
    if (sibling.filename().empty()) sibling = sibling.parent_path();
    sibling += "-falsify";
    if (fs::exists(sibling / "falsify.json")) in.falsify = sibling / "falsify.json";
  }
  if (fs::exists(in.dir / "campaign.json")) return true;
  std::fprintf(stderr, "cablesim: %s is not a campaign folder (no campaign.json)\n", in.dir.c_str());
  return false;
}

bool to_count(const std::string& flag, const std::string& v, size_t& out) {
  char* end = nullptr;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end || n < 0 || n > 100000) {
    std::fprintf(stderr, "cablesim: %s must be a whole number in [0, 100000], got '%s'\n", flag.c_str(), v.c_str());
    return false;
  }
  out = static_cast<size_t>(n);
  return true;
}

// DIR, --out, --worst, --videos; false on bad usage
bool parse(const std::vector<std::string>& args, Inputs& in) {
  std::string dir, out;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool valued = a == "--out" || a == "--worst" || a == "--videos";
    if (valued && i + 1 >= args.size()) {
      std::fprintf(stderr, "cablesim: %s needs a value\n", a.c_str());
      return false;
    }
    if (a == "--out") out = args[++i];
    else if (a == "--worst" && !to_count(a, args[++i], in.worst)) return false;
    else if (a == "--videos" && !to_count(a, args[i + 1], in.videos)) return false;
    else if (a == "--videos") ++i;
    else if (!valued && a.rfind("-", 0) != 0 && dir.empty()) dir = a;
    else if (!valued) {
      std::fprintf(stderr, "cablesim: unexpected argument '%s'\n", a.c_str());
      return false;
    }
  }
  if (dir.empty()) {
    std::fprintf(stderr, "cablesim: usage: report %s\n", kReportUsage);
    return false;
  }
  in.dir = dir;
  in.out = fs::absolute(out.empty() ? in.dir / "report.html" : fs::path(out));
  return true;
}

}  // namespace

void write_campaign_source(const std::string& dir, const std::string& file, const std::vector<std::string>& sets) {
  std::vector<std::string> q;
  for (const auto& s : sets) q.push_back(quote(s));
  fs::create_directories(dir);
  sim::write_file_atomic((fs::path(dir) / "source.json").string(),
                         "{\"file\": " + quote(fs::absolute(file).lexically_normal().string()) + ", \"sets\": " + list(q) + "}\n");
}

Campaign campaign_from_source(const std::string& dir) {
  const std::optional<Source> src = read_source(dir);
  if (!src) throw std::runtime_error(dir + ": no source.json (not a folder cablesim campaign made)");
  return load_campaign(src->file, src->sets);
}

void print_report_hint(const std::string& dir) {
  const fs::path html = fs::path(dir) / "report.html";
  if (fs::exists(html)) {
    std::fprintf(stderr, "report: %s (of an earlier call; cablesim report %s rebuilds it)\n", html.c_str(), dir.c_str());
  } else {
    std::fprintf(stderr, "make its report with: cablesim report %s [--videos K]\n", dir.c_str());
  }
}

int cmd_report(const std::vector<std::string>& args) {
  Inputs in;
  if (!parse(args, in)) return 2;
  if (!resolve(in)) return 4;
  const JsonValue agg = read_json_file((in.dir / "campaign.json").string());
  const JsonValue* fp = agg.find("fingerprint");
  const std::string fingerprint = fp ? fp->string : "";
  Source src;
  const std::optional<Campaign> c = campaign_of(in.dir, fingerprint, src);
  if (!c) src = Source{};
  const std::vector<RunRecord> records = read_records(in.dir.string(), fingerprint);
  fs::create_directories(in.out.parent_path());
  const fs::path extra = in.out.parent_path() / (in.out.stem().string() + ".extra.json");
  sim::write_file_atomic(extra.string(), extras(in, c, src, records));
  const int rc = render::campaign_report(in.dir.string(), in.out.string(), extra.string());
  fs::remove(extra);
  if (rc != 0) {
    std::fprintf(stderr, "cablesim: the report script failed (exit %d): %s\n", rc, render::plots_python());
    return 4;
  }
  std::fprintf(stderr, "report: %s (%.0f kB)\n", in.out.c_str(), fs::file_size(in.out) / 1024.0);
  return 0;
}

}  // namespace cablesim::app
