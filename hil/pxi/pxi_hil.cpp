#include "hil/pxi/pxi_hil.hpp"

#include <filesystem>

namespace hitch::hil::pxi {
namespace {

// Bus endpoints / broker clients, in this order.
enum Node : std::size_t { kCtrl, kTractorSteer, kTrailerSteer, kSpeedValve, kHitchSensor, kWheelEnc, kLogger, kNodes };
constexpr const char* kNodeNames[kNodes] = {"HITCH_CTRL", "TRACTOR_STEER", "TRAILER_STEER", "SPEED_VALVE",
                                            "HITCH_SENSOR", "WHEEL_ENC", "candump"};

}  // namespace

PxiHilConfig pxi_config_from(const RichPlantConfig& plant, PxiTransport transport, const std::string& out_dir) {
  PxiHilConfig c;
  c.transport = transport;
  c.out_dir = out_dir;
  c.seed = plant.seed;
  for (GpsReceiverConfig* g : {&c.tractor_gps, &c.trailer_gps}) {
    g->sigma_m = plant.antennas.gps_sigma_m;
    g->latency_s = plant.antennas.latency_s;
    g->rate_hz = plant.antennas.rate_hz;
  }
  c.trailer_gps.antenna_height_m = 1.5;
  // Distinct, fixed streams per device from the one scenario seed.
  c.tractor_gps.seed = plant.seed * 4 + 1;
  c.trailer_gps.seed = plant.seed * 4 + 2;
  c.sensors.seed = plant.seed * 4 + 3;
  c.sensors.angle_noise_sigma_rad = plant.sensors.angle_noise_sigma_rad;
  c.sensors.angle_resolution_rad = plant.sensors.angle_resolution_rad;
  return c;
}

std::unique_ptr<PxiHil> PxiHil::create(const can_bus::CanDatabase& database, const PxiHilConfig& config,
                                       std::string& error) {
  std::unique_ptr<PxiHil> hil(new PxiHil());
  hil->transport_ = config.transport;
  std::array<can::CanTransport*, kNodes> t{};
  if (config.transport == PxiTransport::kLockstep) {
    hil->bus_ = std::make_unique<can::InProcessCanBus>(can::InProcessCanBusConfig{kNodes + 1, 64, config.seed});
    for (std::size_t i = 0; i < kNodes; ++i) t[i] = &hil->bus_->endpoint(i);
  } else {
    auto opened = can::CanBroker::open(can::CanBrokerConfig{config.broker_socket_path, 16, 256, config.seed});
    if (!opened.broker) {
      error = "CAN broker: " + opened.error;
      return nullptr;
    }
    hil->broker_ = std::move(opened.broker);
    for (std::size_t i = 0; i < kNodes; ++i) {
      auto client = can::UserspaceCanClient::connect(config.broker_socket_path, kNodeNames[i]);
      if (!client.client) {
        error = std::string("CAN node ") + kNodeNames[i] + ": " + client.error;
        return nullptr;
      }
      hil->clients_[i] = std::move(client.client);
      t[i] = hil->clients_[i].get();
    }
    hil->broker_->service(0);  // accept the nodes and read their hellos
  }
  hil->vehicle_transport_ = t[kCtrl];

  const bool logs = !config.out_dir.empty();
  if (logs) {
    std::error_code ec;
    std::filesystem::create_directories(config.out_dir, ec);
    if (ec) {
      error = "cannot create " + config.out_dir + ": " + ec.message();
      return nullptr;
    }
  }
  GpsReceiverConfig gps_configs[2] = {config.tractor_gps, config.trailer_gps};
  for (GpsReceiverConfig& g : gps_configs) g.unix_time_at_zero_s = config.unix_time_at_zero_s;
  const char* log_names[2] = {"/gps_tractor.nmea", "/gps_trailer.nmea"};
  for (std::size_t i = 0; i < 2; ++i) {
    if (!hil->ptys_[i].open(error)) return nullptr;
    if (logs && !hil->nmea_logs_[i].open(config.out_dir + log_names[i], error)) return nullptr;
    hil->receivers_[i] = std::make_unique<GpsReceiverEmulator>(gps_configs[i], &hil->ptys_[i],
                                                               logs ? &hil->nmea_logs_[i] : nullptr);
  }
  if (auto e = hil->actuators_.configure(database, {t[kTractorSteer], t[kTrailerSteer], t[kSpeedValve]}); !e.empty()) {
    error = "actuator nodes: " + e;
    return nullptr;
  }
  if (auto e = hil->sensors_.configure(database, {t[kTractorSteer], t[kTrailerSteer], t[kHitchSensor], t[kWheelEnc]},
                                       config.sensors);
      !e.empty()) {
    error = "sensor nodes: " + e;
    return nullptr;
  }
  if (logs) {
    if (!hil->can_log_.open(config.out_dir + "/can.log", *t[kLogger], config.unix_time_at_zero_s, error)) return nullptr;
    hil->can_log_open_ = true;
  }
  return hil;
}

PxiHil::~PxiHil() {
  std::string ignored;
  close(ignored);
}

void PxiHil::service(std::int64_t now_ns) noexcept {
  if (bus_) {
    bus_->set_time_ns(now_ns);
  } else if (broker_) {
    broker_->service(now_ns);
  }
}

void PxiHil::sense(std::int64_t now_ns, const TractorTrailerPlant& plant) noexcept {
  service(now_ns);
  const PlantPoint tractor = plant.tractor_antenna();
  const PlantPoint trailer = plant.trailer_antenna();
  receivers_[0]->tick(now_ns, tractor.x_m, tractor.y_m);
  receivers_[1]->tick(now_ns, trailer.x_m, trailer.y_m);
  sensors_.tick(now_ns, plant, actuators_);
  if (broker_) broker_->service(now_ns);  // forward the sensor frames towards the vehicle now
}

PlantInputs PxiHil::actuate(std::int64_t now_ns, TractorTrailerPlant& plant) noexcept {
  if (broker_) broker_->service(now_ns);  // forward the vehicle's commands to the nodes
  const PlantInputs inputs = actuators_.tick(now_ns, plant);
  if (broker_) broker_->service(now_ns);
  if (can_log_open_) can_log_.drain();
  return inputs;
}

bool PxiHil::close(std::string& error) {
  bool ok = true;
  if (can_log_open_) {
    can_log_.drain();
    if (!can_log_.close()) {
      error = "writing can.log failed";
      ok = false;
    }
    can_log_open_ = false;
  }
  for (auto& log : nmea_logs_) {
    if (!log.close()) {
      error = "writing an .nmea log failed";
      ok = false;
    }
  }
  return ok;
}

}  // namespace hitch::hil::pxi
