#pragma once
// PNG plots of one HIL run, drawn by hil/report/plot_run.py under the Python that has matplotlib
// (CMake's HITCH_PYTHON, /usr/bin/python3 on Debian; the python3 on PATH may be another one).
// The script is found in the folder compiled in (this source folder) unless the environment
// variable HITCH_REPORT_DIR names another; HITCH_PYTHON in the environment overrides the
// interpreter. Not for the control path: it starts a process and waits for it.
#include <string>

namespace hitch::hil {

// Reads trace.csv, events.jsonl and summary.json (and path.csv when present) in out_dir and
// writes path.png, tracking_error.png, steering.png, slip.png, solver_times.png and modes.png
// there. False with a message in error (the script's own, e.g. "trace.csv: missing column(s):
// est_mu") when an input is missing or malformed, or the interpreter or script cannot be run.
bool write_run_plots(const std::string& out_dir, std::string& error);

// The PNG files write_run_plots writes, in that order.
inline constexpr const char* kRunPlotFiles[] = {"path.png",  "tracking_error.png", "steering.png",
                                                "slip.png",  "solver_times.png",   "modes.png"};

}  // namespace hitch::hil
