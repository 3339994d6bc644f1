#pragma once

#include <cstdint>
#include <mutex>
#include <random>
#include <string>

#include "rteb/core/ackermann_model.hpp"
#include "rteb/core/pose2.hpp"
#include "rteb/core/result.hpp"
#include "rteb/hal/ackermann_drive.hpp"
#include "rteb/hal/export.hpp"

namespace rteb::hal {

/// Settings of `SimulatedAckermannDrive`.
struct SimulatedDriveOptions {
  /// The simulated vehicle's limits; commands are clamped to them.
  rteb::AckermannModel model = rteb::AckermannModel::Hunter2();
  /// Time constant of the first-order lag from commanded to actual speed, seconds (>= 0;
  /// 0 = no lag). The change is also limited by model.max_accel_mps2.
  double speed_time_constant_s = 0.2;
  /// Longest internal integration step, seconds (> 0); `Step` subdivides longer steps.
  double max_integration_step_s = 0.005;
  /// Process noise: white noise added to the speed that moves the vehicle (wheel slip), 1-sigma
  /// in m/s per sqrt(s) (>= 0; 0 = none).
  double speed_process_noise_mps = 0.0;
  /// Process noise on the steering angle that moves the vehicle, rad per sqrt(s) (>= 0).
  double steering_process_noise_rad = 0.0;
  /// Measurement noise added to `ReadMeasurement`'s speed, 1-sigma m/s (>= 0).
  double speed_measurement_noise_mps = 0.0;
  /// Measurement noise added to `ReadMeasurement`'s steering, 1-sigma rad (>= 0).
  double steering_measurement_noise_rad = 0.0;
  /// Seed of the noise generator: equal seeds give equal runs.
  std::uint64_t seed = 1;
  /// When > 0, the drive stops itself if no command arrived for this long (simulation time,
  /// seconds), like a chassis' command watchdog. 0 disables it.
  double command_timeout_s = 0.0;
  /// Pose (rear-axle centre, map frame) at construction and after `Reset()`.
  rteb::Pose2 initial_pose;

  /// True when every field is finite and inside its bound (including `model`); otherwise `why`
  /// names the field.
  RTEB_HAL_EXPORT bool IsValid(std::string* why) const;
};

/// A simulated car-like chassis: integrates the kinematic bicycle model (rear-axle reference:
/// x' = v cos(theta), y' = v sin(theta), theta' = v tan(delta) / L) with the steering angle
/// slewing towards the command at most at `max_steering_rate_radps` and the speed following
/// the command through a first-order lag (time constant `speed_time_constant_s`) bounded by
/// `max_accel_mps2`. Each internal step integrates the arc of constant speed and steering
/// exactly, so a constant command traces a circle of radius L / tan(delta).
///
/// Deterministic: time advances only through `Step(dt_s)`; noise comes from a seeded generator.
/// Thread-safe: every method locks one internal mutex, as the `AckermannDrive` contract asks.
class RTEB_HAL_EXPORT SimulatedAckermannDrive final : public AckermannDrive {
 public:
  /// Default options (Hunter 2.0 limits, no noise).
  SimulatedAckermannDrive();
  /// Throws std::invalid_argument when `options` are invalid.
  explicit SimulatedAckermannDrive(const SimulatedDriveOptions& options);

  CommandOutcome SendCommand(const DriveCommand& command) override;
  /// The actual speed and steering plus measurement noise, stamped with the simulation time.
  /// Never fails.
  rteb::Result<DriveMeasurement> ReadMeasurement() override;
  rteb::Status Stop() override;
  const rteb::AckermannModel& model() const override { return options_.model; }

  /// Advances the simulation by `dt_s` seconds (finite, >= 0, <= 10). Error (and no change)
  /// otherwise.
  rteb::Status Step(double dt_s);

  /// The true pose of the rear-axle centre in the map frame.
  rteb::Pose2 pose() const;
  /// The true (noise-free) speed, m/s.
  double speed_mps() const;
  /// The true steering angle, radians.
  double steering_rad() const;
  /// The command currently in force (after clamping, stops and the watchdog).
  DriveCommand command() const;
  /// Simulation time, seconds since construction or `Reset`.
  double time_s() const;
  /// Distance driven (arc length, always >= 0), metres.
  double odometer_m() const;

  /// Back to `pose` at rest, time 0, command zero, noise generator re-seeded.
  void Reset(const rteb::Pose2& pose);
  /// Back to `options.initial_pose`.
  void Reset();

  const SimulatedDriveOptions& options() const { return options_; }

 private:
  void StepLocked(double h);
  double Gaussian(double stddev);

  SimulatedDriveOptions options_;
  mutable std::mutex mutex_;
  std::mt19937_64 rng_;
  rteb::Pose2 pose_;
  double speed_mps_ = 0.0;
  double steering_rad_ = 0.0;
  DriveCommand command_;
  double time_s_ = 0.0;
  double last_command_time_s_ = 0.0;
  double odometer_m_ = 0.0;
};

}  // namespace rteb::hal
