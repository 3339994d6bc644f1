// Throughput of the hal hot paths: one NMEA sentence parsed, a receiver epoch through the stream
// reader and the localiser, and the geodesy conversions. A receiver at 10 Hz sends ~400 bytes
// per epoch, so anything in microseconds is far from mattering; these guard against regressions.

#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "rteb/hal/geodesy.hpp"
#include "rteb/hal/nmea.hpp"
#include "rteb/hal/nmea_stream_reader.hpp"
#include "rteb/hal/rtk_gps_localizer.hpp"
#include "rteb/hal/simulated_gnss_receiver.hpp"

namespace {

void BM_ParseGga(benchmark::State& state) {
  const std::string line =
      "$GNGGA,092725.00,5109.0262317,N,11401.8407304,W,4,12,0.80,1097.3600,M,-17.000,M,1.0,0000*5C";
  for (auto _ : state) benchmark::DoNotOptimize(rteb::hal::ParseNmeaSentence(line));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * line.size()));
}
BENCHMARK(BM_ParseGga);

/// `state.range(0)` receiver epochs (GGA, RMC, VTG, GST, HDT each) through reader and localiser.
void BM_EpochsThroughReaderAndLocalizer(benchmark::State& state) {
  rteb::hal::SimulatedGnssReceiver receiver;
  std::string bytes;
  const int epochs = static_cast<int>(state.range(0));
  for (int i = 0; i < epochs; ++i) {
    for (const auto& s : receiver.Sample(rteb::Pose2(0.1 * i, 0.0, 0.0), 0.1 * i)) bytes += s;
  }
  for (auto _ : state) {
    rteb::hal::NmeaStreamReader reader;
    rteb::hal::RtkGpsLocalizer localizer(receiver.options().datum);
    for (const auto& r : reader.Feed(bytes)) (void)localizer.AddParseResult(r, 0.0);
    benchmark::DoNotOptimize(localizer.GetPose(0.0));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_EpochsThroughReaderAndLocalizer)->Arg(1)->Arg(10)->Arg(100);

void BM_GeodeticToEnu(benchmark::State& state) {
  const rteb::hal::LocalEnuFrame frame({52.0, -1.0, 80.0});
  rteb::hal::GeodeticPoint p{52.001, -1.002, 81.0};
  for (auto _ : state) {
    benchmark::DoNotOptimize(frame.GeodeticToEnu(p));
    p.latitude_deg += 1e-12;
  }
}
BENCHMARK(BM_GeodeticToEnu);

void BM_EcefToGeodetic(benchmark::State& state) {
  Eigen::Vector3d ecef = rteb::hal::GeodeticToEcef({52.0, -1.0, 80.0});
  for (auto _ : state) {
    benchmark::DoNotOptimize(rteb::hal::EcefToGeodetic(ecef));
    ecef.x() += 1e-6;
  }
}
BENCHMARK(BM_EcefToGeodetic);

}  // namespace

BENCHMARK_MAIN();
