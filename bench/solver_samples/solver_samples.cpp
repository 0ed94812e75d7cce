// hitch_solver_samples: the paper scenario in closed loop (paper_closed_loop.hpp), once per
// controller set and once switching sets every 10 s, with each solver's work per sample
// bracketed by callgrind client requests. Run it under
//   valgrind --tool=callgrind --callgrind-out-file=DIR/cg.out build-budgets/bin/hitch_solver_samples
// and every measured call ends in a dump of its own whose trigger names the sample
// ("sample <seq>"); the program prints one line per dump on stdout,
//   <seq> <run> <solver> <t_s> <ipm_iterations> <cold>
// so that bench/solver_budgets.py can join the two. Without valgrind the client requests are
// no-ops and the lines still come out (the iteration histogram needs no valgrind). With
// --profile it issues none, for a profile of whole functions over the run
// (valgrind --tool=callgrind --collect-atstart=no --toggle-collect=...).
// Solvers: cooperative_tractor, independent_trailer, centralized, decentralized_tractor,
// decentralized_trailer, nmhe. A sample of an NMPC is its prepare + feedback; the first sample
// after a switch also carries the controller's reset (the cold start: the stack's select() is
// one dump, in which the parser finds each NmpcController::reset). An NMHE sample is one GPS
// period's gps_step (the window's means and one estimator update), in the cooperative run
// only (the estimator does not depend on the controller set, and 3500 samples suffice).
#include <valgrind/callgrind.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <string>

#include "bench/solver_samples/paper_closed_loop.hpp"
#include "contracts/path/paper_path.hpp"

namespace {

using hitch::bench::PaperClosedLoop;
using hitch::control_stack::ControllerSetKind;
using hitch::control_stack::ControlStack;

constexpr double kSwitchEvery_s = 10.0;

const char* solver_name(ControllerSetKind kind, int component) {
  switch (kind) {
    case ControllerSetKind::kCooperative: return component == 0 ? "cooperative_tractor" : "independent_trailer";
    case ControllerSetKind::kCentralized: return "centralized";
    case ControllerSetKind::kDecentralized: return component == 0 ? "decentralized_tractor" : "decentralized_trailer";
  }
  return "unknown";
}

const char* set_name(ControllerSetKind kind) {
  switch (kind) {
    case ControllerSetKind::kCooperative: return "cooperative";
    case ControllerSetKind::kCentralized: return "centralized";
    case ControllerSetKind::kDecentralized: return "decentralized";
  }
  return "unknown";
}

// --profile: no client requests, for a profile of the whole run (valgrind --toggle-collect).
bool g_brackets = true;

// Ends the bracket of whatever ran since the last zeroing in a dump named by its sequence number.
void dump(std::uint64_t seq) {
  if (!g_brackets) return;
  const std::string label = "sample " + std::to_string(seq);
  CALLGRIND_DUMP_STATS_AT(label.c_str());
}

void zero() {
  if (g_brackets) CALLGRIND_ZERO_STATS;
}

// The controller sets read this clock before, between and after their components' solves
// (ControllerSet::step): the first read starts the bracket, each later one ends a component's.
class BracketClock final : public hitch::ocp::SolverClock {
 public:
  void begin(std::uint64_t first_seq) noexcept {
    reads_ = 0;
    seq_ = first_seq;
  }
  std::int64_t now_ns() const noexcept override {
    if (reads_++ == 0) {
      zero();
    } else {
      dump(seq_ + static_cast<std::uint64_t>(reads_ - 2));
    }
    return 0;
  }
  int components_ended() const noexcept { return reads_ - 1; }

 private:
  mutable int reads_ = 0;
  std::uint64_t seq_ = 0;
};

struct Run {
  const char* name;
  ControllerSetKind first;
  bool switching;
  bool estimator;  // the NMHE's samples are measured too
};

std::uint64_t g_seq = 0;

int run(const Run& r, const hitch::reference::Path& path) {
  PaperClosedLoop loop(path, r.first);
  if (!loop.ready() || loop.start() != hitch::nmhe::NmheStatus::kOk) {
    std::fprintf(stderr, "hitch_solver_samples: %s: the loop did not start\n", r.name);
    return 1;
  }
  BracketClock clock;
  constexpr std::array<ControllerSetKind, 3> kOrder{ControllerSetKind::kCooperative, ControllerSetKind::kCentralized,
                                                   ControllerSetKind::kDecentralized};
  int next_switch = 1;
  bool cold = true;  // the first sample after start() or a switch
  std::uint64_t reset_seq = 0;
  bool have_reset = false;
  double worst_error_m = 0.0;
  while (!loop.finished()) {
    loop.tick(
        [&](ControlStack& stack, const hitch::control_stack::GpsPositions& fix) {
          if (!r.estimator) {
            stack.gps_step(fix, PaperClosedLoop::kTick_s * PaperClosedLoop::kGpsEvery);
            return;
          }
          zero();
          stack.gps_step(fix, PaperClosedLoop::kTick_s * PaperClosedLoop::kGpsEvery);
          const std::uint64_t seq = g_seq++;
          dump(seq);
          std::printf("%llu %s nmhe %.2f %d 0\n", static_cast<unsigned long long>(seq), r.name, loop.time_s(),
                      stack.estimator_estimate().qp_iterations);
        },
        [&](ControlStack& stack) {
          if (r.switching && loop.time_s() >= next_switch * kSwitchEvery_s) {
            const ControllerSetKind kind = kOrder[static_cast<std::size_t>(next_switch) % kOrder.size()];
            ++next_switch;
            zero();
            stack.select(kind);
            reset_seq = g_seq++;
            dump(reset_seq);
            have_reset = true;
            cold = true;
          }
          clock.begin(g_seq);
          stack.control_step(&clock);
          const auto& set = stack.controllers();
          const ControllerSetKind kind = stack.active_controller();
          for (int i = 0; i < clock.components_ended(); ++i) {
            std::printf("%llu %s %s %.2f %d %d\n", static_cast<unsigned long long>(g_seq++), r.name,
                        solver_name(kind, i), loop.time_s(), set.last_qp_iterations(i), cold ? 1 : 0);
          }
          if (have_reset) {
            // The reset's dump is the cold start of every component of the set that took over.
            std::printf("%llu %s reset:%s %.2f 0 1\n", static_cast<unsigned long long>(reset_seq), r.name,
                        set_name(kind), loop.time_s());
            have_reset = false;
          }
          cold = false;
        });
    if (!loop.past_end()) worst_error_m = std::max({worst_error_m, loop.tractor_error_m(), loop.trailer_error_m()});
  }
  std::fprintf(stderr, "hitch_solver_samples: %s: %.1f s, worst tracking error before the path's end %.3f m\n", r.name, loop.time_s(),
               worst_error_m);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--profile") {
    g_brackets = false;
  } else if (argc > 1) {
    std::fprintf(stderr, "usage: hitch_solver_samples [--profile]\n");
    return 2;
  }
  const auto path = hitch::reference::paper_path();
  constexpr std::array<Run, 4> kRuns{Run{"cooperative", ControllerSetKind::kCooperative, false, true},
                                     Run{"centralized", ControllerSetKind::kCentralized, false, false},
                                     Run{"decentralized", ControllerSetKind::kDecentralized, false, false},
                                     Run{"switching", ControllerSetKind::kCooperative, true, false}};
  for (const Run& r : kRuns) {
    if (run(r, path) != 0) return 1;
  }
  return 0;
}
