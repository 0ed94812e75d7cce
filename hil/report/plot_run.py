"""Plots of one HIL run (docs/hil-interface.md outputs), from the files `hitch hil run` writes.

    plot_run.py OUT_DIR

Reads OUT_DIR/trace.csv, OUT_DIR/summary.json, OUT_DIR/events.jsonl and, when present,
OUT_DIR/path.csv (x_m,y_m: the planned path, hil/report/path_csv.hpp). Writes into OUT_DIR:
path.png, tracking_error.png, steering.png, slip.png, solver_times.png, modes.png.
Exit 0 when every plot was written; 2 with "plot_run: FILE[:LINE]: message" on stderr when an
input is missing or malformed (a missing file or column, a value that is not a number).
"""
import csv
import json
import math
import os
import sys

plt = None  # matplotlib.pyplot, imported once the inputs are known to be good (it takes a second)

REQUIRED_COLUMNS = [
    "t_s", "mode",
    "true_x_t_m", "true_y_t_m", "true_theta_rad", "true_x_i_m", "true_y_i_m", "true_psi_rad",
    "est_x_t_m", "est_y_t_m", "est_theta_rad", "est_x_i_m", "est_y_i_m", "est_psi_rad",
    "est_mu", "est_kappa", "est_eta", "true_mu", "true_kappa", "true_eta",
    "v_mps", "beta_rad", "cmd_delta_t_rad", "cmd_delta_i_rad", "delta_t_rad", "delta_i_rad",
]
TEXT_COLUMNS = {"mode"}
OPTIONAL_NUMERIC_COLUMNS = ["ref_x_t_m", "ref_y_t_m", "ref_x_i_m", "ref_y_i_m", "ref_delta_t_rad", "ref_delta_i_rad",
                            "error_tractor_m", "error_trailer_m", "est_mu_std", "est_kappa_std", "est_eta_std"]
# Ordered by severity (the supervisor's modes, docs/hil-interface.md).
MODE_ORDER = ["IDLE", "COOPERATIVE", "CENTRALIZED", "DECENTRALIZED", "SAFE_STOP", "STOPPED"]
DEG = 180.0 / math.pi


class InputError(Exception):
    pass


def read_trace(path):
    if not os.path.isfile(path):
        raise InputError(f"{path}: missing (a HIL run writes it)")
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if header is None:
            raise InputError(f"{path}: empty, no header row")
        header = [h.strip() for h in header]
        missing = [c for c in REQUIRED_COLUMNS if c not in header]
        if missing:
            raise InputError(f"{path}: missing column(s): {', '.join(missing)}")
        raw = {name: [] for name in header}
        for line_no, row in enumerate(reader, start=2):
            if not row:
                continue
            if len(row) != len(header):
                raise InputError(f"{path}:{line_no}: {len(row)} fields, the header has {len(header)}")
            for name, text in zip(header, row):
                raw[name].append((line_no, text))
    return Trace(path, raw)


class Trace:
    """Columns by name; a column is converted to numbers when a plot first asks for it, so a
    column no plot uses (a solve status, a segment kind, anything a later version adds) may hold
    text, while a bad value in a plotted column is an error naming its line."""

    def __init__(self, path, raw):
        self.path = path
        self.raw = raw
        self.numbers = {}
        if not raw["t_s"]:
            raise InputError(f"{path}: no samples after the header")

    def __contains__(self, name):
        return name in self.raw

    def __iter__(self):
        return iter(self.raw)

    def __getitem__(self, name):
        if name in TEXT_COLUMNS:
            return [text for _, text in self.raw[name]]
        if name not in self.numbers:
            values = []
            for line_no, text in self.raw[name]:
                try:
                    values.append(float(text))
                except ValueError:
                    raise InputError(f"{self.path}:{line_no}: {name}: '{text}' is not a number") from None
            self.numbers[name] = values
        return self.numbers[name]


def read_summary(path):
    if not os.path.isfile(path):
        raise InputError(f"{path}: missing (a HIL run writes it)")
    with open(path) as f:
        try:
            summary = json.load(f)
        except json.JSONDecodeError as e:
            raise InputError(f"{path}:{e.lineno}: not JSON: {e.msg}") from None
    if not isinstance(summary, dict):
        raise InputError(f"{path}: must hold a JSON object")
    return summary


def read_events(path):
    if not os.path.isfile(path):
        raise InputError(f"{path}: missing (a HIL run writes it)")
    events = []
    with open(path) as f:
        for line_no, line in enumerate(f, start=1):
            if not line.strip():
                continue
            try:
                event = json.loads(line)
            except json.JSONDecodeError as e:
                raise InputError(f"{path}:{line_no}: not JSON: {e.msg}") from None
            if not isinstance(event, dict):
                raise InputError(f"{path}:{line_no}: an event must be a JSON object")
            events.append(event)
    return events


def read_path(path):
    if not os.path.isfile(path):
        return None
    xs, ys = [], []
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if reader.fieldnames is None or "x_m" not in reader.fieldnames or "y_m" not in reader.fieldnames:
            raise InputError(f"{path}: needs columns x_m,y_m")
        for line_no, row in enumerate(reader, start=2):
            try:
                xs.append(float(row["x_m"]))
                ys.append(float(row["y_m"]))
            except (TypeError, ValueError):
                raise InputError(f"{path}:{line_no}: x_m,y_m must be numbers") from None
    return xs, ys


def closest_distances(xs, ys, path_xy):
    """Distance from each point to the polyline's vertices (path.csv is sampled finely)."""
    px, py = path_xy
    out = []
    for x, y in zip(xs, ys):
        out.append(min(math.hypot(x - a, y - b) for a, b in zip(px, py)))
    return out


def save(fig, out_dir, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, name), dpi=110)
    plt.close(fig)


def title_of(summary):
    return "{} ({} controller, {} reference, seed {})".format(
        summary.get("scenario", "?"), summary.get("controller", "?"), summary.get("reference", "?"),
        summary.get("seed", "?"))


def plot_path(trace, path_xy, summary, out_dir):
    fig, ax = plt.subplots(figsize=(8, 6))
    if path_xy is not None:
        ax.plot(path_xy[0], path_xy[1], color="0.6", lw=3, label="path")
    for body, suffix, color in (("tractor", "t", "tab:blue"), ("trailer", "i", "tab:orange")):
        ax.plot(trace[f"true_x_{suffix}_m"], trace[f"true_y_{suffix}_m"], color=color, lw=1.2, label=f"{body} (true)")
        ax.plot(trace[f"est_x_{suffix}_m"], trace[f"est_y_{suffix}_m"], color=color, lw=0.8, ls="--",
                label=f"{body} (estimate)")
        ref_x, ref_y = f"ref_x_{suffix}_m", f"ref_y_{suffix}_m"
        if ref_x in trace and ref_y in trace:
            ax.plot(trace[ref_x], trace[ref_y], color=color, lw=0, marker=".", ms=2, label=f"{body} reference")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Path and trajectories\n" + title_of(summary), fontsize=10)
    save(fig, out_dir, "path.png")


def plot_errors(trace, path_xy, summary, out_dir, trace_path):
    t = trace["t_s"]
    if "error_tractor_m" in trace and "error_trailer_m" in trace:
        errors = {"tractor": trace["error_tractor_m"], "trailer": trace["error_trailer_m"]}
    elif path_xy is not None:
        errors = {"tractor": closest_distances(trace["true_x_t_m"], trace["true_y_t_m"], path_xy),
                  "trailer": closest_distances(trace["true_x_i_m"], trace["true_y_i_m"], path_xy)}
    else:
        raise InputError(f"{trace_path}: missing columns error_tractor_m, error_trailer_m "
                         "(or a path.csv beside it to compute them)")
    fig, ax = plt.subplots(figsize=(9, 4))
    for body, color in (("tractor", "tab:blue"), ("trailer", "tab:orange")):
        ax.plot(t, [100.0 * e for e in errors[body]], color=color, lw=1, label=body)
    corridor = summary.get("corridor_m")
    if isinstance(corridor, (int, float)):
        ax.axhline(100.0 * corridor, color="tab:red", ls=":", label="corridor")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("distance to path [cm]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Tracking error per body", fontsize=10)
    save(fig, out_dir, "tracking_error.png")


def plot_steering(trace, out_dir):
    t = trace["t_s"]
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for ax, body, suffix, bound_deg in ((axes[0], "tractor", "t", 35.0), (axes[1], "trailer", "i", 25.0)):
        ref = f"ref_delta_{suffix}_rad"
        if ref in trace:
            ax.plot(t, [DEG * v for v in trace[ref]], lw=1, label="controller reference")
        ax.plot(t, [DEG * v for v in trace[f"cmd_delta_{suffix}_rad"]], lw=1, ls="--", label="actuator command")
        ax.plot(t, [DEG * v for v in trace[f"delta_{suffix}_rad"]], lw=1, label="measured")
        for sign in (1.0, -1.0):
            ax.axhline(sign * bound_deg, color="0.5", ls=":", lw=0.8)
        ax.set_ylabel(f"{body} steering [deg]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    axes[1].set_xlabel("t [s]")
    axes[0].set_title("Steering: reference, command, measured", fontsize=10)
    save(fig, out_dir, "steering.png")


def plot_slip(trace, out_dir):
    t = trace["t_s"]
    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    for ax, name in zip(axes, ("mu", "kappa", "eta")):
        ax.plot(t, trace[f"true_{name}"], lw=1.5, color="0.4", label="true")
        est = trace[f"est_{name}"]
        if f"est_{name}_std" in trace:  # the estimator's own 2-sigma interval, when the trace has it
            std = trace[f"est_{name}_std"]
            ax.fill_between(t, [e - 2.0 * s for e, s in zip(est, std)], [e + 2.0 * s for e, s in zip(est, std)],
                            color="tab:green", alpha=0.2, lw=0, label="estimate \u00b1 2\u03c3")
        ax.plot(t, est, lw=1, color="tab:green", label="estimate")
        ax.set_ylabel(name)
        ax.set_ylim(0.2, 1.05)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    axes[2].set_xlabel("t [s]")
    axes[0].set_title("Slip coefficients: NMHE estimate against the plant's truth", fontsize=10)
    save(fig, out_dir, "slip.png")


def solver_time_columns(trace):
    return [c for c in trace if c.startswith("solve_us_") or c.endswith("_solve_us")]


def plot_solver_times(trace, summary, out_dir):
    per_sample = solver_time_columns(trace)
    fig, ax = plt.subplots(figsize=(9, 4))
    solver = summary.get("solver", {})
    if per_sample:
        for column in per_sample:
            ax.plot(trace["t_s"], [v * 1e-3 for v in trace[column]], lw=0.8, label=column)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("solve time [ms]")
        ax.set_yscale("log")
    elif isinstance(solver, dict) and solver:
        names = sorted(solver)
        width = 0.25
        for k, stat in enumerate(("median_us", "p99_us", "max_us")):
            values = [float(solver[n].get(stat, float("nan"))) * 1e-3 for n in names]
            ax.bar([i + (k - 1) * width for i in range(len(names))], values, width, label=stat[:-3])
        ax.set_xticks(range(len(names)), names)
        ax.set_ylabel("solve time [ms]")
        ax.set_yscale("log")
    else:
        ax.text(0.5, 0.5, "no solver ran", ha="center", va="center", transform=ax.transAxes)
    ax.axhline(200.0, color="tab:red", ls=":", label="control period (200 ms)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Solver time per controller (wall clock, not replayed)", fontsize=10)
    save(fig, out_dir, "solver_times.png")


def mode_changes(trace, summary):
    modes = summary.get("modes")
    if isinstance(modes, list) and modes:
        return [(float(m.get("t_s", 0.0)), str(m.get("mode", "?"))) for m in modes if isinstance(m, dict)]
    changes, last = [], None
    for t, m in zip(trace["t_s"], trace["mode"]):
        if m != last:
            changes.append((t, m))
            last = m
    return changes


def fault_marks(summary, events):
    """(kind, at_s, end_s or None, detected_at_s or None) per injected fault."""
    marks = []
    faults = summary.get("faults")
    if isinstance(faults, list):
        for f in faults:
            if not isinstance(f, dict) or not isinstance(f.get("at_s"), (int, float)):
                continue
            duration = f.get("duration_s")
            end = f["at_s"] + duration if isinstance(duration, (int, float)) else None
            detected = f.get("detected_at_s")
            marks.append((str(f.get("kind", "fault")), float(f["at_s"]), end,
                          float(detected) if isinstance(detected, (int, float)) else None))
    if not marks:
        for e in events:
            if "fault" in str(e.get("event", "")) and isinstance(e.get("t_s"), (int, float)):
                marks.append((str(e.get("kind", e.get("event"))), float(e["t_s"]), None, None))
    return marks


def plot_modes(trace, summary, events, out_dir):
    t_end = trace["t_s"][-1]
    changes = mode_changes(trace, summary)
    levels = {m: i for i, m in enumerate(MODE_ORDER)}
    for _, m in changes:
        levels.setdefault(m, len(levels))
    fig, ax = plt.subplots(figsize=(9, 4))
    xs, ys = [], []
    for i, (t, m) in enumerate(changes):
        t_next = changes[i + 1][0] if i + 1 < len(changes) else t_end
        xs += [t, t_next]
        ys += [levels[m], levels[m]]
    ax.plot(xs, ys, color="black", lw=2, label="mode")
    for k, (kind, at_s, end_s, detected_s) in enumerate(fault_marks(summary, events)):
        color = plt.cm.tab10(k % 10)
        ax.axvspan(at_s, end_s if end_s is not None else t_end, color=color, alpha=0.15)
        ax.axvline(at_s, color=color, lw=1, label=f"{kind} at {at_s:.1f} s")
        if detected_s is not None:
            ax.axvline(detected_s, color=color, lw=1, ls="--", label=f"{kind} detected {detected_s:.2f} s")
    ax.set_yticks(range(len(levels)), sorted(levels, key=levels.get))
    ax.set_xlim(0.0, max(t_end, 1e-6))
    ax.set_xlabel("t [s]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title("Mode timeline with injected faults (shaded) and their detection (dashed)", fontsize=10)
    save(fig, out_dir, "modes.png")


def load_pyplot():
    global plt
    import matplotlib
    matplotlib.use("Agg")  # no display: the HIL runs headless and in parallel
    import matplotlib.pyplot as pyplot
    plt = pyplot


def main(argv):
    if len(argv) != 2:
        print("usage: plot_run.py OUT_DIR", file=sys.stderr)
        return 2
    out_dir = argv[1]
    trace_path = os.path.join(out_dir, "trace.csv")
    try:
        trace = read_trace(trace_path)
        # Every column a plot reads is converted now, so bad input stops before any PNG is written.
        for column in REQUIRED_COLUMNS + OPTIONAL_NUMERIC_COLUMNS + solver_time_columns(trace):
            if column in trace:
                trace[column]
        summary = read_summary(os.path.join(out_dir, "summary.json"))
        events = read_events(os.path.join(out_dir, "events.jsonl"))
        path_xy = read_path(os.path.join(out_dir, "path.csv"))
        if path_xy is None and not ("error_tractor_m" in trace and "error_trailer_m" in trace):
            raise InputError(f"{trace_path}: missing columns error_tractor_m, error_trailer_m "
                             "(or a path.csv beside it to compute them)")
        load_pyplot()
        plot_path(trace, path_xy, summary, out_dir)
        plot_errors(trace, path_xy, summary, out_dir, trace_path)
        plot_steering(trace, out_dir)
        plot_slip(trace, out_dir)
        plot_solver_times(trace, summary, out_dir)
        plot_modes(trace, summary, events, out_dir)
    except InputError as e:
        print(f"plot_run: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"plot_run: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
