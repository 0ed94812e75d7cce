// GPS driver benchmarks: parsing one sentence as the serial driver does on every line.
#include <benchmark/benchmark.h>

#include <string_view>

#include "components/gps/enu.hpp"
#include "components/gps/nmea_parser.hpp"

namespace {

// A Trimble RTK-fixed GGA with 8-decimal minutes, from GPSD's nmea-rtk.log.
constexpr std::string_view kRtkGga =
    "$GNGGA,133859.80,4134.50180205,N,09345.03586649,W,4,19,0.7,280.827,M,-31.442,M,5.8,0002*6D\r\n";

void BM_NmeaParseGga(benchmark::State& state) {
  hitch::gps::Sentence sentence;
  for (auto _ : state) {
    std::string_view line = kRtkGga;
    benchmark::DoNotOptimize(line);
    const auto result = hitch::gps::parse_nmea_sentence(line, sentence);
    benchmark::DoNotOptimize(result);
    benchmark::DoNotOptimize(sentence);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(kRtkGga.size()));
}
BENCHMARK(BM_NmeaParseGga);

void BM_GeodeticToEnu(benchmark::State& state) {
  const hitch::gps::LocalEnuFrame frame({41.574965910, -93.750571901, 246.719});
  hitch::gps::Geodetic point{41.575, -93.7505, 247.0};
  for (auto _ : state) {
    benchmark::DoNotOptimize(point);
    benchmark::DoNotOptimize(frame.to_enu(point));
  }
}
BENCHMARK(BM_GeodeticToEnu);

}  // namespace
