// Real-time mode: the CAN broker on a Unix socket with a client per node, the pseudo-terminals
// read as they fill, the wall clock paced at 10 ms ticks (about 1.5 s of wall time).
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "contracts/dbc/dbc_parser.hpp"
#include "components/vehicle_io/can_actuator_link.hpp"
#include "components/vehicle_io/can_sensor_link.hpp"
#include "components/vehicle_io/gps_link.hpp"
#include "hil/pxi/pxi_hil.hpp"

namespace hitch::hil::pxi {
namespace {

TEST(PxiRealTimeTest, VehicleSideRunsAgainstTheBrokerBusOnTheWallClock) {
  const char* dir = std::getenv("HITCH_SOURCE_DIR");
  can_bus::CanDatabase db;
  std::string error;
  ASSERT_TRUE(can_bus::load_dbc_file(std::string(dir ? dir : ".") + "/schemas/hitch.dbc", db, error)) << error;
  const RichPlantConfig plant_config = rich_plant_config_from(PlantSpec{}, 3);
  TractorTrailerPlant plant(plant_config, 0.0, 0.0, 0.0);
  PxiHilConfig config = pxi_config_from(plant_config, PxiTransport::kRealTime, "");
  config.broker_socket_path = (std::filesystem::temp_directory_path() / ("hitch_pxi_rt_" + std::to_string(::getpid()) + ".sock")).string();
  auto hil = PxiHil::create(db, config, error);
  ASSERT_NE(hil, nullptr) << error;
  ASSERT_NE(hil->broker(), nullptr);
  EXPECT_EQ(hil->broker()->connected_clients(), 7u);

  vehicle_io::GpsLink gps;
  vehicle_io::GpsLinkConfig gps_config;
  gps_config.tractor.device_path = hil->serial_path(GpsAntenna::kTractor);
  gps_config.trailer.device_path = hil->serial_path(GpsAntenna::kTrailer);
  gps_config.datum = config.tractor_gps.datum;
  ASSERT_EQ(gps.configure(gps_config), "");
  vehicle_io::CanSensorLink sensors;
  vehicle_io::CanActuatorLink actuators;
  ASSERT_EQ(sensors.configure(db, hil->vehicle_transport()), "");
  ASSERT_EQ(actuators.configure(db, hil->vehicle_transport()), "");

  const auto start = std::chrono::steady_clock::now();
  auto run = [&](int from_tick, int to_tick, bool command) {
    for (int k = from_tick; k < to_tick; ++k) {
      std::this_thread::sleep_until(start + std::chrono::milliseconds(10 * k));
      const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start).count();
      hil->sense(now, plant);
      gps.poll(now);
      sensors.poll(now);
      if (command) actuators.step(now, vehicle_io::ActuatorCommands{0.1, 0.0, 40.0, true}, vehicle_io::ControllerNodeState::kOperational);
      plant.advance(hil->actuate(now, plant), 0.01);
    }
  };
  run(0, 100, true);
  const std::int64_t t1 = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(gps.fix(vehicle_io::Antenna::kTractor).fixes, 15u);
  EXPECT_GE(gps.fix(vehicle_io::Antenna::kTrailer).fixes, 15u);
  EXPECT_NEAR(gps.fix(vehicle_io::Antenna::kTractor).east_m, plant.tractor_antenna().x_m, 0.2);
  EXPECT_TRUE(sensors.measurement(vehicle_io::MeasuredSignal::kTractorSteering, t1).valid);
  EXPECT_TRUE(sensors.measurement(vehicle_io::MeasuredSignal::kSpeed, t1).valid);
  EXPECT_EQ(hil->actuator_nodes().state(ActuatorNode::kTractorSteer), ActuatorState::kActive);
  EXPECT_GT(plant.state().wheel_speed_mps, 0.3);
  run(100, 140, false);  // 400 ms without commands
  EXPECT_EQ(hil->actuator_nodes().state(ActuatorNode::kSpeedValve), ActuatorState::kHolding);
  EXPECT_TRUE(plant.state().braking);
  std::filesystem::remove(config.broker_socket_path);
}

}  // namespace
}  // namespace hitch::hil::pxi
