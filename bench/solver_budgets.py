#!/usr/bin/env python3
"""Instructions per sample of every solver over the paper scenario in closed loop.

Runs hitch_solver_samples (bench/solver_samples) under callgrind, where each solver sample
ends in a dump of its own, and reports per solver the median and maximum instructions
(callgrind's Ir) per sample, the maximum of the cold samples (the first after a start or a
controller switch, its reset included) and the histogram of IPM iterations per sample.

  solver_budgets.py BINARY [--json OUT] [--write-budgets FILE] [--check FILE] [--keep DIR]

--check FILE fails (exit 1) when a solver's maximum is more than FILE's `tolerance` (0.10)
above its budget, or its maximum over its median above FILE's `max_over_median` (the
deterministic worst-case target, 1.6). --write-budgets FILE writes the measured maxima as the budgets. Instruction
counts depend on the compiler and flags: the budgets hold for the build FILE names.
"""
import argparse
import collections
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

TRIGGER = re.compile(r"^desc: Trigger: Client Request: sample (\d+)$")
TOTALS = re.compile(r"^(?:totals|summary): (\d+)")


# A controller set's reset: its components' NmpcController<Problem>::reset calls, by problem.
RESET_CALL = re.compile(r"NmpcController<hitch::nmpc::(\w+)>::reset\(")
RESET_SOLVER = {
    ("cooperative", "CooperativeTractorProblem"): "cooperative_tractor",
    ("cooperative", "TrailerProblem"): "independent_trailer",
    ("centralized", "CentralizedProblem"): "centralized",
    ("decentralized", "TractorProblem"): "decentralized_tractor",
    ("decentralized", "TrailerProblem"): "decentralized_trailer",
}


def read_dump(path):
    """(seq, Ir, {problem: inclusive Ir of its NmpcController::reset calls}) of one dump."""
    seq = ir = None
    resets = collections.Counter()
    names = {}
    callee = None
    after_calls = False
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            line = line.rstrip("\n")
            if after_calls:
                after_calls = False
                if callee:
                    resets[callee] += int(line.split()[1])
                continue
            # Callgrind names a function once, at its first mention, with "fn=(id) name" or
            # "cfn=(id) name"; later mentions give the id alone.
            if line.startswith("fn="):
                m = re.match(r"fn=\((\d+)\) (.*)$", line)
                if m:
                    names[m.group(1)] = m.group(2)
                continue
            if line.startswith("cfn="):
                m = re.match(r"cfn=\((\d+)\)(?: (.*))?$", line)
                if m.group(2):
                    names[m.group(1)] = m.group(2)
                reset = RESET_CALL.search(names.get(m.group(1), ""))
                callee = reset.group(1) if reset else None
                continue
            if line.startswith("calls="):
                after_calls = True
                continue
            m = TRIGGER.match(line)
            if m:
                seq = int(m.group(1))
                continue
            m = TOTALS.match(line)
            if m:
                ir = int(m.group(1))
    return seq, ir, resets


def read_dumps(folder):
    """seq -> (Ir, resets) of every dump of the run in folder."""
    counts = {}
    for name in os.listdir(folder):
        seq, ir, resets = read_dump(os.path.join(folder, name))
        if seq is not None and ir is not None:
            counts[seq] = (ir, resets)
    return counts


def run_callgrind(binary, folder):
    command = ["valgrind", "--tool=callgrind", "--dump-line=no", "--dump-instr=no",
               "--callgrind-out-file=" + os.path.join(folder, "cg.out"), binary]
    done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, check=False)
    if done.returncode != 0:
        sys.stderr.write(done.stderr)
        raise SystemExit(f"solver_budgets.py: {binary} under callgrind exited with {done.returncode}")
    for line in done.stderr.splitlines():
        if line.startswith("hitch_solver_samples:"):
            print(line)
    return done.stdout.splitlines()


def samples(lines, counts):
    """(solver, ir, iterations, cold) per sample. A set's reset (its dump's NmpcController::reset
    calls, inclusive) joins the cold sample of the component it started."""
    rows = []
    resets = {}
    for line in lines:
        seq, run, solver, t_s, iterations, cold = line.split()
        seq = int(seq)
        if seq not in counts:
            raise SystemExit(f"solver_budgets.py: no callgrind dump for sample {seq} ({line})")
        if solver.startswith("reset:"):
            kind = solver.split(":", 1)[1]
            for problem, ir in counts[seq][1].items():
                resets[(run, t_s, RESET_SOLVER[(kind, problem)])] = ir
            continue
        rows.append([run, solver, t_s, counts[seq][0], int(iterations), cold == "1"])
    for row in rows:
        if row[5]:
            row[3] += resets.get((row[0], row[2], row[1]), 0)
    return [(r[1], r[3], r[4], r[5]) for r in rows]


def summarise(rows):
    by_solver = collections.defaultdict(list)
    for solver, ir, iterations, cold in rows:
        by_solver[solver].append((ir, iterations, cold))
    report = {}
    for solver, values in sorted(by_solver.items()):
        irs = [v[0] for v in values]
        cold = [v[0] for v in values if v[2]]
        median = statistics.median(irs)
        histogram = collections.Counter(v[1] for v in values)
        report[solver] = {
            "samples": len(irs),
            "median_ir": int(median),
            "max_ir": max(irs),
            "max_over_median": round(max(irs) / median, 3),
            "cold_samples": len(cold),
            "cold_max_ir": max(cold) if cold else None,
            "ipm_iterations": {str(k): histogram[k] for k in sorted(histogram)},
        }
    return report


def print_table(report):
    print(f"{'solver':24} {'samples':>7} {'median Ir':>11} {'max Ir':>11} {'max/med':>7} {'cold max':>11}  IPM iterations: samples")
    for solver, r in report.items():
        hist = " ".join(f"{k}:{v}" for k, v in r["ipm_iterations"].items())
        cold = r["cold_max_ir"] if r["cold_max_ir"] is not None else "-"
        print(f"{solver:24} {r['samples']:7} {r['median_ir']:11} {r['max_ir']:11} {r['max_over_median']:7.3f} {cold:>11}  {hist}")


def check(report, budgets_file):
    with open(budgets_file, encoding="utf-8") as f:
        budgets = json.load(f)
    tolerance = budgets.get("tolerance", 0.10)
    failed = False
    for solver, budget in budgets["solvers"].items():
        if solver not in report:
            print(f"FAIL {solver}: not measured")
            failed = True
            continue
        limit = budget["max_ir"] * (1.0 + tolerance)
        measured = report[solver]["max_ir"]
        verdict = "ok" if measured <= limit else "FAIL"
        failed = failed or measured > limit
        print(f"{verdict} {solver}: max {measured} Ir against budget {budget['max_ir']} (+{tolerance:.0%}: {int(limit)})")
        ratio_limit = budgets.get("max_over_median")
        if ratio_limit is not None and solver in report:
            ratio = report[solver]["max_ir"] / report[solver]["median_ir"]
            verdict = "ok" if ratio <= ratio_limit else "FAIL"
            failed = failed or ratio > ratio_limit
            print(f"{verdict} {solver}: max / median {ratio:.3f} against {ratio_limit}")
    return not failed


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("binary")
    parser.add_argument("--json")
    parser.add_argument("--write-budgets")
    parser.add_argument("--check")
    parser.add_argument("--keep", help="keep the callgrind dumps in this folder")
    args = parser.parse_args()
    if args.keep:
        os.makedirs(args.keep, exist_ok=True)
        folder = args.keep
        lines = run_callgrind(args.binary, folder)
    else:
        with tempfile.TemporaryDirectory(prefix="hitch-budgets-") as folder:
            lines = run_callgrind(args.binary, folder)
            counts = read_dumps(folder)
    if args.keep:
        counts = read_dumps(folder)
    report = summarise(samples(lines, counts))
    print_table(report)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(report, f, indent=2)
            f.write("\n")
    if args.write_budgets:
        budgets = {
            "doc": "Instructions (callgrind Ir) per sample of each solver over the paper scenario in closed loop "
                   "(bench/solver_budgets.py on hitch_solver_samples): the measured maximum is the budget; "
                   "the CI fails when a maximum grows more than `tolerance` past it, or a maximum exceeds "
                   "`max_over_median` times its median. Valid for the build named in `build`.",
            "build": "Release, g++ 12, -march=x86-64-v3 (HITCH_NATIVE=OFF; valgrind 3.19 has no AVX-512)",
            "tolerance": 0.10,
            "max_over_median": 1.6,
            "solvers": {s: {"max_ir": r["max_ir"], "median_ir": r["median_ir"]} for s, r in report.items()},
        }
        with open(args.write_budgets, "w", encoding="utf-8") as f:
            json.dump(budgets, f, indent=2)
            f.write("\n")
    if args.check and not check(report, args.check):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
