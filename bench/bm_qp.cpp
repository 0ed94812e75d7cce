// QP backends on the two reference QPs of /work/shared/bench (N = 15, nx = 6, nu = 2).
// Each benchmark iteration is one solve, timed alone (manual time); the counters give the
// median and p99 of those per-solve times, as HPIPM's table in the bench README does.
//   BM_QpRiccati/<qp>, BM_QpSparseLdl/<qp>: cold start, tolerance 1e-8, objective checked
//   BM_QpRiccatiFeedback/<qp>: the RTI feedback re-solve (measured x_0 differs from the
//     predicted one by 1 cm, 0.3 deg per body), after solve() + prepare_resolve() untimed
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "components/ocp/qp_json.hpp"
#include "components/ocp/riccati_ipm.hpp"
#include "components/ocp/sparse_ldl_ipm.hpp"

namespace {
using hitch::ocp::OcpQp;
using hitch::ocp::QpSolution;
using hitch::ocp::SolveBudget;
using hitch::ocp::SolveStatus;

struct ReferenceQp {
  const char* name;
  const char* file;
  double objective;
};
constexpr ReferenceQp kReferences[] = {
    {"inactive", "ocp-qp-inactive.json", -1.8749039028},
    {"active", "ocp-qp-active.json", -6.8388076902},
};

const std::string kFolder = HITCH_SOURCE_DIR "/../shared/bench";

class SolveTimes {
 public:
  explicit SolveTimes(benchmark::State& state) : state_(state) { samples_us_.reserve(1 << 20); }
  void add(double seconds) {
    state_.SetIterationTime(seconds);
    samples_us_.push_back(seconds * 1e6);
  }
  void report(int iterations) {
    if (samples_us_.empty()) return;
    std::sort(samples_us_.begin(), samples_us_.end());
    auto at = [this](double q) {
      return samples_us_[static_cast<std::size_t>(q * static_cast<double>(samples_us_.size() - 1))];
    };
    state_.counters["median_us"] = at(0.5);
    state_.counters["p99_us"] = at(0.99);
    state_.counters["ipm_iterations"] = iterations;
  }

 private:
  benchmark::State& state_;
  std::vector<double> samples_us_;
};

double elapsed_s(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

template <typename Solver>
void solve_reference(benchmark::State& state, const ReferenceQp& ref) {
  const auto file = hitch::ocp::read_reference_qp_json(kFolder + "/" + ref.file);
  if (!file.qp) {
    state.SkipWithError(("reference QPs not found (" + file.error + ")").c_str());
    return;
  }
  const OcpQp<6, 2>& qp = *file.qp;
  auto solver = std::make_unique<Solver>(qp.horizon());
  QpSolution<6, 2> sol(qp.horizon());
  SolveBudget budget;
  budget.tolerance = 1e-8;
  SolveTimes times(state);
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const SolveStatus status = solver->solve(qp, sol, budget);
    times.add(elapsed_s(start));
    if (status != SolveStatus::kSuccess ||
        std::abs(sol.objective - ref.objective) > 1e-8 * std::abs(ref.objective)) {
      state.SkipWithError("wrong solution: status or objective differs from the reference");
      return;
    }
  }
  times.report(sol.iterations);
}

void feedback_resolve(benchmark::State& state, const ReferenceQp& ref) {
  const auto file = hitch::ocp::read_reference_qp_json(kFolder + "/" + ref.file);
  if (!file.qp) {
    state.SkipWithError(("reference QPs not found (" + file.error + ")").c_str());
    return;
  }
  const OcpQp<6, 2>& qp = *file.qp;
  hitch::ocp::RiccatiIpmSolver<6, 2> solver(qp.horizon());
  QpSolution<6, 2> sol(qp.horizon());
  SolveBudget budget;
  budget.tolerance = 1e-8;
  Eigen::Matrix<double, 6, 1> measured = qp.initial_state;
  measured += (Eigen::Matrix<double, 6, 1>() << 0.01, -0.01, 0.005, 0.01, -0.01, 0.005).finished();
  SolveTimes times(state);
  for (auto _ : state) {
    if (solver.solve(qp, sol, budget) != SolveStatus::kSuccess || !solver.prepare_resolve()) {
      state.SkipWithError("preparation solve failed");
      return;
    }
    const auto start = std::chrono::steady_clock::now();
    const SolveStatus status = solver.resolve_with_initial_state(measured, sol, budget);
    times.add(elapsed_s(start));
    if (status != SolveStatus::kSuccess) {
      state.SkipWithError("feedback re-solve did not converge");
      return;
    }
  }
  times.report(sol.iterations);
}

[[maybe_unused]] const bool kRegistered = [] {
  for (const ReferenceQp& ref : kReferences) {
    benchmark::RegisterBenchmark((std::string("BM_QpRiccati/") + ref.name).c_str(),
                                 [&ref](benchmark::State& s) {
                                   solve_reference<hitch::ocp::RiccatiIpmSolver<6, 2>>(s, ref);
                                 })
        ->UseManualTime()
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark((std::string("BM_QpSparseLdl/") + ref.name).c_str(),
                                 [&ref](benchmark::State& s) {
                                   solve_reference<hitch::ocp::SparseLdlIpmSolver<6, 2>>(s, ref);
                                 })
        ->UseManualTime()
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark((std::string("BM_QpRiccatiFeedback/") + ref.name).c_str(),
                                 [&ref](benchmark::State& s) { feedback_resolve(s, ref); })
        ->UseManualTime()
        ->Unit(benchmark::kMicrosecond);
  }
  return true;
}();

}  // namespace
