// The vehicle graph's base tick: every component of deployments/hil-lockstep.yaml stepped once
// (both receivers, the CAN input, the low-level loops, the supervisor, the actuator output,
// with their ports, health and watchdogs), against the HIL's PXI devices and plant in
// lockstep, on ticks that release no solve. Only the vehicle's tick is timed (manual time):
// the HIL's sensing, actuation and plant step around it are not.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "app/hil_run/hil_vehicle.hpp"
#include "contracts/dbc/dbc_parser.hpp"
#include "contracts/path/paper_path.hpp"
#include "hil/plant/tractor_trailer_plant.hpp"
#include "hil/scenario/scenario.hpp"

namespace {

using namespace hitch;

constexpr std::int64_t kTick_ns = 10'000'000;

void BM_VehicleGraphTick(benchmark::State& state) {
  const auto loaded = hil::load_scenario_file(std::string(HITCH_SOURCE_DIR) + "/hil/scenarios/paper-default.yaml");
  if (!loaded.ok()) std::abort();
  const hil::Scenario& scenario = *loaded.scenario;
  std::string error;
  const auto built_path = reference::Path::create(scenario.path_start, scenario.segments, error);
  if (!built_path) std::abort();
  const reference::Path& path = *built_path;
  can_bus::CanDatabase database;
  if (!can_bus::load_dbc_file(std::string(HITCH_SOURCE_DIR) + "/schemas/hitch.dbc", database, error)) std::abort();
  const hil::RichPlantConfig plant_config = hil::rich_plant_config_from(scenario.plant, scenario.seed);
  // The trailer's axle at the path's start, the tractor's rear axle 2.4 m ahead (beta = 0).
  hil::TractorTrailerPlant plant(plant_config, 2.4, 0.0, 0.0);
  const auto pxi = hil::pxi::pxi_config_from(plant_config, hil::pxi::PxiTransport::kLockstep, "");
  auto hil = hil::pxi::PxiHil::create(database, pxi, error);
  if (!hil) std::abort();
  hil::VehicleContext context;
  context.scenario = &scenario;
  context.path = &path;
  context.database = &database;
  context.plant = &plant_config;
  context.hil = hil.get();
  context.pxi = &pxi;
  auto vehicle = app::make_hil_vehicle(context, error);
  if (!vehicle) {
    std::fprintf(stderr, "%s\n", error.c_str());
    std::abort();
  }
  const int control_ticks = vehicle->control_every_ticks();
  std::int64_t tick = 0;
  auto one_tick = [&](bool timed) {
    const std::int64_t now = tick * kTick_ns;
    hil->sense(now, plant);
    const auto start = std::chrono::steady_clock::now();
    vehicle->step(now);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (timed) state.SetIterationTime(elapsed);
    plant.advance(hil->actuate(now, plant), 0.01);
    ++tick;
  };
  for (int k = 0; k < 1000; ++k) one_tick(false);  // started and tracking
  for (auto _ : state) {
    // The estimator releases at 5k+3 and the controllers at the control group's offset 3.
    while (tick % 5 == 3 || tick % control_ticks == 3) one_tick(false);
    one_tick(true);
  }
  benchmark::DoNotOptimize(vehicle->observation().sent_delta_t_rad);
}
BENCHMARK(BM_VehicleGraphTick)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace
