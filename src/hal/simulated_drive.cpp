#include "rteb/hal/simulated_drive.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rteb::hal {

bool SimulatedDriveOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& msg) {
    if (why) *why = "SimulatedDriveOptions: " + msg;
    return false;
  };
  std::string model_why;
  if (!model.IsValid(&model_why)) return fail("model: " + model_why);
  if (!(std::isfinite(speed_time_constant_s) && speed_time_constant_s >= 0.0)) {
    return fail("speed_time_constant_s must be finite and >= 0");
  }
  if (!(std::isfinite(max_integration_step_s) && max_integration_step_s >= 1e-6 && max_integration_step_s <= 1.0)) {
    return fail("max_integration_step_s must be in [1e-6, 1]");
  }
  for (const auto& [value, name] : {std::pair<double, const char*>{speed_process_noise_mps, "speed_process_noise_mps"},
                                    {steering_process_noise_rad, "steering_process_noise_rad"},
                                    {speed_measurement_noise_mps, "speed_measurement_noise_mps"},
                                    {steering_measurement_noise_rad, "steering_measurement_noise_rad"},
                                    {command_timeout_s, "command_timeout_s"}}) {
    if (!(std::isfinite(value) && value >= 0.0)) return fail(std::string(name) + " must be finite and >= 0");
  }
  if (!initial_pose.IsFinite()) return fail("initial_pose must be finite");
  return true;
}

namespace {
const SimulatedDriveOptions& Checked(const SimulatedDriveOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  return options;
}
}  // namespace

SimulatedAckermannDrive::SimulatedAckermannDrive() : SimulatedAckermannDrive(SimulatedDriveOptions()) {}

SimulatedAckermannDrive::SimulatedAckermannDrive(const SimulatedDriveOptions& options)
    : options_(Checked(options)), rng_(options.seed), pose_(options.initial_pose) {}

CommandOutcome SimulatedAckermannDrive::SendCommand(const DriveCommand& command) {
  CommandOutcome outcome = ClampCommand(options_.model, command);
  std::lock_guard<std::mutex> lock(mutex_);
  if (outcome.accepted()) {
    command_ = outcome.applied;
  } else {
    command_.speed_mps = 0.0;  // rejected: stop, steering held
    outcome.applied = command_;  // what the drive now follows
  }
  last_command_time_s_ = time_s_;
  return outcome;
}

rteb::Result<DriveMeasurement> SimulatedAckermannDrive::ReadMeasurement() {
  std::lock_guard<std::mutex> lock(mutex_);
  DriveMeasurement m;
  m.speed_mps = speed_mps_ + Gaussian(options_.speed_measurement_noise_mps);
  m.steering_rad = steering_rad_ + Gaussian(options_.steering_measurement_noise_rad);
  m.stamp_s = time_s_;
  return rteb::Result<DriveMeasurement>::Ok(m);
}

rteb::Status SimulatedAckermannDrive::Stop() {
  std::lock_guard<std::mutex> lock(mutex_);
  command_.speed_mps = 0.0;
  return rteb::Status::Ok();
}

rteb::Status SimulatedAckermannDrive::Step(double dt_s) {
  if (!(std::isfinite(dt_s) && dt_s >= 0.0 && dt_s <= 10.0)) {
    return rteb::Status::Error("SimulatedAckermannDrive::Step: dt_s must be finite and in [0, 10]");
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (dt_s == 0.0) return rteb::Status::Ok();
  // At most 1e7 steps (10 s at the smallest step allowed), counted in double so that the
  // conversion to int cannot overflow.
  const double wanted = std::ceil(dt_s / options_.max_integration_step_s - 1e-9);
  const int steps = static_cast<int>(std::clamp(wanted, 1.0, 1e7));
  const double h = dt_s / steps;
  for (int i = 0; i < steps; ++i) StepLocked(h);
  return rteb::Status::Ok();
}

double SimulatedAckermannDrive::Gaussian(double stddev) {
  if (stddev <= 0.0) return 0.0;
  std::normal_distribution<double> normal(0.0, stddev);
  return normal(rng_);
}

void SimulatedAckermannDrive::StepLocked(double h) {
  const rteb::AckermannModel& m = options_.model;
  if (options_.command_timeout_s > 0.0 && time_s_ - last_command_time_s_ > options_.command_timeout_s) {
    command_.speed_mps = 0.0;  // watchdog: no command for too long
  }
  // Steering slews towards the command at the rate limit.
  const double steering_before = steering_rad_;
  const double max_turn = m.max_steering_rate_radps * h;
  steering_rad_ += std::clamp(command_.steering_rad - steering_rad_, -max_turn, max_turn);
  // Speed: first-order lag (exact discretisation), bounded by the acceleration limit.
  const double speed_before = speed_mps_;
  const double alpha =
      options_.speed_time_constant_s > 0.0 ? 1.0 - std::exp(-h / options_.speed_time_constant_s) : 1.0;
  const double max_dv = m.max_accel_mps2 * h;
  speed_mps_ += std::clamp(alpha * (command_.speed_mps - speed_mps_), -max_dv, max_dv);

  // The motion over the step uses the step's mean speed and steering (exact for the piecewise
  // linear ramps of the rate and acceleration limits). Process noise perturbs the motion, not
  // the actuator state: white noise of density q (per sqrt(s)) has standard deviation
  // q / sqrt(h) over a step of h.
  const double root_h = std::sqrt(h);
  const double v = 0.5 * (speed_before + speed_mps_) + Gaussian(options_.speed_process_noise_mps / root_h);
  const double delta = std::clamp(0.5 * (steering_before + steering_rad_) +
                                      Gaussian(options_.steering_process_noise_rad / root_h),
                                  -0.49 * rteb::kPi, 0.49 * rteb::kPi);

  // Exact arc of constant speed and curvature over h.
  const double kappa = std::tan(delta) / m.wheelbase_m;
  const double ds = v * h;
  const double theta0 = pose_.theta();
  const double dtheta = kappa * ds;
  double dx, dy;
  if (std::abs(dtheta) < 1e-9) {
    // Second-order expansion of the arc (exact limit as kappa -> 0).
    dx = ds * (std::cos(theta0) - 0.5 * dtheta * std::sin(theta0));
    dy = ds * (std::sin(theta0) + 0.5 * dtheta * std::cos(theta0));
  } else {
    dx = (std::sin(theta0 + dtheta) - std::sin(theta0)) / kappa;
    dy = (std::cos(theta0) - std::cos(theta0 + dtheta)) / kappa;
  }
  pose_ = rteb::Pose2(pose_.x() + dx, pose_.y() + dy, theta0 + dtheta);
  odometer_m_ += std::abs(ds);
  time_s_ += h;
}

rteb::Pose2 SimulatedAckermannDrive::pose() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pose_;
}

double SimulatedAckermannDrive::speed_mps() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return speed_mps_;
}

double SimulatedAckermannDrive::steering_rad() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return steering_rad_;
}

DriveCommand SimulatedAckermannDrive::command() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return command_;
}

double SimulatedAckermannDrive::time_s() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return time_s_;
}

double SimulatedAckermannDrive::odometer_m() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return odometer_m_;
}

void SimulatedAckermannDrive::Reset(const rteb::Pose2& pose) {
  std::lock_guard<std::mutex> lock(mutex_);
  rng_.seed(options_.seed);
  pose_ = pose;
  speed_mps_ = 0.0;
  steering_rad_ = 0.0;
  command_ = DriveCommand{};
  time_s_ = 0.0;
  last_command_time_s_ = 0.0;
  odometer_m_ = 0.0;
}

void SimulatedAckermannDrive::Reset() { Reset(options_.initial_pose); }

}  // namespace rteb::hal
