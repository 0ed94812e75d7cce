// `hitch demo`: the paper's experiment in the HIL (hil/scenarios/paper-default.yaml) with the
// cooperative, centralized and decentralized controllers, three runs in parallel, printed beside
// the paper's figures, plots in out/demo/<controller>/ (hil/campaign/controller_comparison.hpp);
// then a representative subset of the scenario suite on the dynamic plant, cooperative against
// decentralized, and where that reproduces the paper's cooperation gap
// (hil/campaign/suite_comparison.hpp; --suite full for the whole suite on both plants, none to skip).
// `hitch demo --nominal`: the paper's path in closed loop on the nominal model instead, tracking
// errors per body and solver times per controller (app/demo/). docs/demo.md.
#include <fmt/core.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "app/demo/closed_loop.hpp"
#include "contracts/path/paper_path.hpp"
#include "contracts/controller_set.hpp"
#include "hil/campaign/controller_comparison.hpp"
#include "hil/campaign/suite_comparison.hpp"
#include "tools/hitch/command_registry.hpp"

namespace {

// The demo is not replayed in lockstep: wall-clock solver times are what it reports.
class SteadySolverClock final : public hitch::ocp::SolverClock {
 public:
  std::int64_t now_ns() const noexcept override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
};

void print_tracking_row(const char* body, const hitch::demo::BodyTracking& tracking) {
  fmt::print("  {:<8} {:>8.2f} {:>8.2f} {:>6}   {:>8.2f} {:>8.2f} {:>6}\n", body, 100.0 * tracking.straight.mean_m,
             100.0 * tracking.straight.max_m, tracking.straight.samples, 100.0 * tracking.curve.mean_m,
             100.0 * tracking.curve.max_m, tracking.curve.samples);
}

struct DemoArguments {
  bool nominal = false;
  std::string controller = "cooperative";
  std::string reference = "preview";
  double speed_mps = 1.0;
  std::string scenario;
  std::string out = "out/demo";
  bool no_plots = false;
  std::string suite = "subset";
};

int run_hil(const DemoArguments& args) {
  hitch::hil::campaign::ComparisonOptions options;
  options.scenario_file = args.scenario.empty() ? hitch::hil::campaign::default_paper_scenario() : args.scenario;
  options.out_dir = args.out;
  options.plots = !args.no_plots;
  fmt::print("hitch demo: running {} with {} controller sets in parallel ...\n", options.scenario_file,
             options.controllers.size());
  std::fflush(stdout);
  const auto outcome = hitch::hil::campaign::compare_controllers(options);
  if (outcome.exit_code == 2) {
    for (const auto& e : outcome.errors) fmt::print(stderr, "{}\n", e);
    return 2;
  }
  fmt::print("{}", hitch::hil::campaign::comparison_table(outcome, options.scenario_file));
  for (const auto& e : outcome.errors) fmt::print(stderr, "hitch demo: {}\n", e);
  if (args.suite == "none") return outcome.exit_code;

  namespace campaign = hitch::hil::campaign;
  campaign::SuiteOptions suite;
  suite.suite_dir = (std::filesystem::path(campaign::default_paper_scenario()).parent_path() / "suite").string();
  suite.out_dir = (std::filesystem::path(args.out) / "suite").string();
  const bool full = args.suite == "full";
  suite.scenarios = full ? campaign::all_suite_scenarios() : campaign::representative_suite_scenarios();
  if (full) suite.plants = {"kinematic", "dynamic"};
  fmt::print("\nhitch demo: running {} suite scenario(s) x {} plant(s) x 2 controller sets ...\n", suite.scenarios.size(),
             suite.plants.size());
  std::fflush(stdout);
  const auto compared = campaign::compare_on_suite(suite);
  for (const auto& e : compared.errors) fmt::print(stderr, "hitch demo: {}\n", e);
  if (compared.exit_code == 2) return 2;
  if (!compared.rows.empty()) fmt::print("{}", campaign::suite_table(compared, suite));
  fmt::print("Suite campaign: {}/campaign.md\n", compared.campaign_dir);
  return outcome.exit_code != 0 ? outcome.exit_code : compared.exit_code;
}

int run_nominal(const DemoArguments& args) {
  hitch::demo::DemoOptions options;
  if (const auto set = hitch::contracts::parse_tracking_set(args.controller)) {
    options.controller = *set;
  } else {
    fmt::print(stderr, "hitch demo: --controller must be cooperative, centralized or decentralized\n");
    return 2;
  }
  if (args.reference == "preview") {
    options.reference = hitch::reference::ReferenceMode::kPreview;
  } else if (args.reference == "lookahead") {
    options.reference = hitch::reference::ReferenceMode::kLookahead;
  } else {
    fmt::print(stderr, "hitch demo: --reference must be preview or lookahead\n");
    return 2;
  }
  options.speed_mps = args.speed_mps;

  const hitch::reference::Path path = hitch::reference::paper_path();
  const SteadySolverClock clock;
  const hitch::demo::DemoResult result = hitch::demo::run_demo(path, options, clock);
  if (result.samples == 0) {
    fmt::print(stderr, "hitch demo: {}\n", result.error);
    return 1;
  }

  fmt::print("hitch demo: paper path ({:.1f} m), {} controller, {} reference, {:.2f} m/s, {:.0f} Hz\n",
             path.length_m(), args.controller, args.reference, options.speed_mps,
             1.0 / options.nmpc.interval_s);
  fmt::print("nominal plant: RK4 {:.0f} ms steps, mu {} kappa {} eta {}, steering applied directly\n",
             1e3 * options.plant_step_s, options.slips.longitudinal, options.slips.tractor_side,
             options.slips.trailer_side);
  fmt::print("{} after {} samples ({:.1f} s simulated)\n\n",
             result.completed ? "path completed" : ("stopped: " + result.error), result.samples, result.sim_time_s);
  fmt::print("tracking error [cm]   straight: mean      max  samples    curve: mean      max  samples\n");
  print_tracking_row("tractor", result.tractor);
  print_tracking_row("trailer", result.trailer);
  fmt::print("\nsolver time per sample (prepare + feedback) [us]\n");
  fmt::print("  {:<12} {:>8} {:>8} {:>8} {:>8}\n", "controller", "median", "p99", "max", "samples");
  for (const auto& controller : result.controllers) {
    fmt::print("  {:<12} {:>8.1f} {:>8.1f} {:>8.1f} {:>8}\n", controller.name, controller.solve_time.median_us,
               controller.solve_time.p99_us, controller.solve_time.max_us, controller.solve_time.samples);
  }
  fmt::print("samples with a solve status other than success: {}\n", result.failed_samples);
  return result.completed ? 0 : 1;
}

const bool registered = hitch::cli::register_command(
    "demo", "The paper's experiment in the HIL with three controller sets beside the paper's figures (--nominal: "
            "on the nominal model)",
    [](CLI::App& sub) {
      auto args = std::make_shared<DemoArguments>();
      sub.add_flag("--nominal", args->nominal, "Nominal-model closed loop instead of the HIL");
      sub.add_option("--scenario", args->scenario, "HIL scenario (default hil/scenarios/paper-default.yaml)");
      sub.add_option("--out", args->out, "HIL output folder, one subfolder per controller")->capture_default_str();
      sub.add_flag("--no-plots", args->no_plots, "HIL: skip the PNG plots");
      sub.add_option("--suite", args->suite,
                     "HIL: the scenario suite after the paper's scenario: subset (5 scenarios, dynamic plant), full "
                     "(all 10 on both plants) or none")
          ->check(CLI::IsMember({"subset", "full", "none"}))
          ->capture_default_str();
      sub.add_option("--controller", args->controller, "--nominal: cooperative | centralized | decentralized")
          ->capture_default_str();
      sub.add_option("--reference", args->reference, "--nominal: preview | lookahead")->capture_default_str();
      sub.add_option("--speed-mps", args->speed_mps, "--nominal: planned speed [m/s]")->capture_default_str();
      sub.callback([args] { hitch::cli::set_exit_code(args->nominal ? run_nominal(*args) : run_hil(*args)); });
    });

}  // namespace
