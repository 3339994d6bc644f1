// How to put a real chassis and a real RTK receiver behind rteb::hal (docs/hal.md walks through
// it). Two parts:
//
//  1. ExampleCanChassis: an AckermannDrive for a chassis commanded over a CAN-like bus: it
//     clamps with ClampCommand, encodes frames, and decodes feedback frames that a receive thread
//     hands it. Here the "bus" is a loopback into SimulatedAckermannDrive, so the example runs
//     anywhere; on a robot it would be a SocketCAN socket.
//  2. The receiver side: bytes as they come from a serial port -> NmeaStreamReader ->
//     RtkGpsLocalizer -> a pose in the map frame, or the reason there is none.
//
// Usage:
//   hal_driver                 simulated chassis and receiver, 10 s of driving on an arc
//   hal_driver <nmea-file>     replay a recorded NMEA log (or a serial device configured with
//                              `stty -F /dev/ttyUSB0 115200 raw`); the datum is the first fix

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include "rteb/hal/ackermann_drive.hpp"
#include "rteb/hal/nmea_stream_reader.hpp"
#include "rteb/hal/rtk_gps_localizer.hpp"
#include "rteb/hal/simulated_drive.hpp"
#include "rteb/hal/simulated_gnss_receiver.hpp"

namespace {

/// An 8-byte frame: speed in mm/s and steering in mrad, both little-endian int16.
struct CanFrame {
  std::uint32_t id = 0;
  std::uint8_t data[8] = {};
};
constexpr std::uint32_t kCommandId = 0x111;
constexpr std::uint32_t kFeedbackId = 0x221;

void PutInt16(std::uint8_t* p, double value) {
  // Saturate before the cast: a double outside int16's range would be undefined behaviour.
  const auto v = static_cast<std::int16_t>(std::clamp(std::lround(value), -32768L, 32767L));
  p[0] = static_cast<std::uint8_t>(v & 0xff);
  p[1] = static_cast<std::uint8_t>((v >> 8) & 0xff);
}
double GetInt16(const std::uint8_t* p) { return static_cast<std::int16_t>(p[0] | (p[1] << 8)); }

/// The driver. Thread-safety as the AckermannDrive contract asks: one mutex guards the state that
/// both the control thread (SendCommand/Stop/ReadMeasurement) and the bus receive thread
/// (OnFrame) touch; the bus write itself must be thread-safe (a SocketCAN write is).
class ExampleCanChassis final : public rteb::hal::AckermannDrive {
 public:
  using BusWrite = std::function<bool(const CanFrame&)>;
  ExampleCanChassis(const rteb::AckermannModel& model, BusWrite write) : model_(model), write_(std::move(write)) {}

  rteb::hal::CommandOutcome SendCommand(const rteb::hal::DriveCommand& command) override {
    rteb::hal::CommandOutcome outcome = rteb::hal::ClampCommand(model_, command);
    if (!outcome.accepted()) {
      (void)Stop();  // the contract: a rejected command stops the vehicle
      return outcome;
    }
    if (!Write(outcome.applied)) {
      outcome.status = rteb::hal::CommandStatus::kDeviceError;
      outcome.message = "CAN write failed";
    }
    return outcome;
  }

  rteb::Result<rteb::hal::DriveMeasurement> ReadMeasurement() override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!feedback_) return rteb::Result<rteb::hal::DriveMeasurement>::Error("no feedback frame received yet");
    return rteb::Result<rteb::hal::DriveMeasurement>::Ok(*feedback_);
  }

  rteb::Status Stop() override {
    rteb::hal::DriveCommand stop;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop.steering_rad = last_sent_.steering_rad;  // hold the steering
    }
    return Write(stop) ? rteb::Status::Ok() : rteb::Status::Error("CAN write failed");
  }

  const rteb::AckermannModel& model() const override { return model_; }

  /// Called by the bus receive thread for every frame; `stamp_s` is the receive time.
  void OnFrame(const CanFrame& frame, double stamp_s) {
    if (frame.id != kFeedbackId) return;
    std::lock_guard<std::mutex> lock(mutex_);
    feedback_ = rteb::hal::DriveMeasurement{GetInt16(frame.data) / 1000.0, GetInt16(frame.data + 2) / 1000.0, stamp_s};
  }

 private:
  bool Write(const rteb::hal::DriveCommand& c) {
    CanFrame frame;
    frame.id = kCommandId;
    PutInt16(frame.data, c.speed_mps * 1000.0);
    PutInt16(frame.data + 2, c.steering_rad * 1000.0);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_sent_ = c;
    }
    return write_(frame);
  }

  const rteb::AckermannModel model_;
  const BusWrite write_;
  std::mutex mutex_;
  rteb::hal::DriveCommand last_sent_;
  std::optional<rteb::hal::DriveMeasurement> feedback_;
};

void PrintPose(double t, const rteb::hal::LocalizedPose& p) {
  if (p.ok()) {
    std::printf("%6.2f  x %8.3f  y %8.3f  theta %7.3f  sigma_xy %.3f m  (%s, %s)\n", t, p.pose_in_map.x(),
                p.pose_in_map.y(), p.pose_in_map.theta(), std::sqrt(p.covariance(0, 0)),
                rteb::hal::ToString(p.fix_quality), rteb::hal::ToString(p.heading_source));
  } else {
    std::printf("%6.2f  no pose: %s: %s\n", t, rteb::hal::ToString(p.status), p.message.c_str());
  }
}

int RunSimulated() {
  // The "chassis" at the other end of the bus.
  rteb::hal::SimulatedAckermannDrive chassis;
  ExampleCanChassis driver(chassis.model(), [&chassis](const CanFrame& f) {
    chassis.SendCommand({GetInt16(f.data) / 1000.0, GetInt16(f.data + 2) / 1000.0});
    return true;
  });

  rteb::hal::SimulatedGnssOptions gnss;
  gnss.antenna_in_base_m = Eigen::Vector2d(0.35, 0.0);
  gnss.fix_schedule = {{6.0, rteb::hal::GnssFixQuality::kRtkFloat}, {7.0, rteb::hal::GnssFixQuality::kRtkFixed}};
  rteb::hal::SimulatedGnssReceiver receiver(gnss);

  rteb::hal::RtkGpsLocalizer::Options options;
  options.antenna_in_base_m = gnss.antenna_in_base_m;  // measured on the vehicle
  rteb::hal::RtkGpsLocalizer localizer(gnss.datum, options);
  rteb::hal::NmeaStreamReader reader;

  const rteb::hal::CommandOutcome outcome = driver.SendCommand({2.0, 0.2});  // 2 m/s is too fast
  std::printf("command: %s %s\n", rteb::hal::ToString(outcome.status), outcome.message.c_str());
  std::printf("  time  pose in the map frame (ENU about %.4f, %.4f)\n", gnss.datum.latitude_deg,
              gnss.datum.longitude_deg);
  for (int i = 1; i <= 100; ++i) {
    (void)chassis.Step(0.1);
    const double t = chassis.time_s();
    // Feedback frame from the chassis, as the bus receive thread would deliver it.
    const rteb::hal::DriveMeasurement m = chassis.ReadMeasurement().value();
    CanFrame feedback;
    feedback.id = kFeedbackId;
    PutInt16(feedback.data, m.speed_mps * 1000.0);
    PutInt16(feedback.data + 2, m.steering_rad * 1000.0);
    driver.OnFrame(feedback, t);
    // The receiver's bytes arrive in serial-port-sized chunks.
    std::string bytes;
    for (const std::string& s : receiver.Sample(chassis.pose(), t)) bytes += s;
    for (std::size_t pos = 0; pos < bytes.size(); pos += 32) {
      for (const auto& result : reader.Feed(std::string_view(bytes).substr(pos, 32))) {
        (void)localizer.AddParseResult(result, t);
      }
    }
    if (i % 10 == 0) {
      PrintPose(t, localizer.GetPose(t));
      std::printf("        truth x %8.3f  y %8.3f  theta %7.3f   measured speed %.2f m/s\n", chassis.pose().x(),
                  chassis.pose().y(), chassis.pose().theta(), driver.ReadMeasurement().value().speed_mps);
    }
  }
  (void)driver.Stop();
  std::printf("sentences ok %zu, failed %zu\n", reader.statistics().sentences_ok, reader.statistics().sentences_failed);
  return 0;
}

int RunReplay(const char* path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "cannot open %s\n", path);
    return 1;
  }
  rteb::hal::NmeaStreamReader reader;
  std::optional<rteb::hal::RtkGpsLocalizer> localizer;
  rteb::hal::RtkGpsLocalizer::Options options;
  options.min_fix_quality = rteb::hal::GnssFixQuality::kRtkFloat;
  const auto start = std::chrono::steady_clock::now();
  char chunk[64];
  while (in.read(chunk, sizeof(chunk)) || in.gcount() > 0) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (const auto& result : reader.Feed(std::string_view(chunk, static_cast<std::size_t>(in.gcount())))) {
      if (!result.ok()) {
        if (result.status != rteb::hal::NmeaStatus::kUnsupportedSentence) {
          std::printf("%6.2f  skipped: %s: %s\n", t, rteb::hal::ToString(result.status), result.message.c_str());
        }
        continue;
      }
      const auto* gga = std::get_if<rteb::hal::GgaSentence>(&result.sentence->message);
      if (!localizer && gga && gga->latitude_deg) {
        const rteb::hal::GeodeticPoint datum{*gga->latitude_deg, *gga->longitude_deg,
                                             gga->altitude_msl_m.value_or(0.0) + gga->geoid_separation_m.value_or(0.0)};
        localizer.emplace(datum, options);
      }
      if (!localizer) continue;
      (void)localizer->AddParseResult(result, t);
      if (gga) PrintPose(t, localizer->GetPose(t));
    }
  }
  std::printf("sentences ok %zu, failed %zu, bytes skipped %zu\n", reader.statistics().sentences_ok,
              reader.statistics().sentences_failed, reader.statistics().bytes_discarded);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return argc > 1 ? RunReplay(argv[1]) : RunSimulated(); }
