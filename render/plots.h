// the paper's figures of a run, drawn by plots.py (matplotlib, Agg backend).
#pragma once

#include <string>
#include <vector>

namespace cablesim::render {

// runs plots.py on the given folders. a run folder (with log.csv) gets its figures in
// RUN_DIR/plots/; a folder of runs gets every run's figures and, in FOLDER/plots/, the box
// plot of NMPC solve time against the number of UAVs. solve_time_png, if not empty, also
// writes that box plot over all the given runs. returns the script's exit status
// (0 = all figures written, -1 = the interpreter could not be started).
int plot_runs(const std::vector<std::string>& run_dirs, const std::string& solve_time_png = "");

// box plots of the full control step and of the feedback time against the
// number of UAVs, from the per-step timings of bench_nmpc --csv, into png.
// returns the script's exit status (1: unreadable or incomplete CSV).
int plot_bench(const std::string& bench_csv, const std::string& png);

// the campaign report (report.py beside plots.py): one HTML file out_html from the campaign
// folder, with the extras of extra_json (empty: none). returns the script's exit status.
int campaign_report(const std::string& folder, const std::string& out_html, const std::string& extra_json);

// the interpreter and script used (compiled in from CMake: CABLESIM_PYTHON)
const char* plots_python();
const char* plots_script();

}  // namespace cablesim::render
