#include "rteb/hal/ackermann_drive.hpp"

#include <algorithm>
#include <cmath>
#include <locale>
#include <sstream>

namespace rteb::hal {

const char* ToString(CommandStatus status) {
  switch (status) {
    case CommandStatus::kAccepted:
      return "accepted";
    case CommandStatus::kClamped:
      return "clamped";
    case CommandStatus::kRejected:
      return "rejected";
    case CommandStatus::kDeviceError:
      return "device error";
  }
  return "unknown";
}

CommandOutcome ClampCommand(const rteb::AckermannModel& model, const DriveCommand& requested) {
  CommandOutcome out;
  out.requested = requested;
  if (!std::isfinite(requested.speed_mps) || !std::isfinite(requested.steering_rad)) {
    out.status = CommandStatus::kRejected;
    out.applied = DriveCommand{};
    out.message = std::string("command rejected: ") +
                  (!std::isfinite(requested.speed_mps) ? "speed_mps" : "steering_rad") +
                  " is not finite; stopping";
    return out;
  }
  const double v = std::clamp(requested.speed_mps, -model.max_reverse_speed_mps, model.max_speed_mps);
  const double d = std::clamp(requested.steering_rad, -model.max_steering_rad, model.max_steering_rad);
  out.applied = DriveCommand{v, d};
  out.speed_clamped = v != requested.speed_mps;
  out.steering_clamped = d != requested.steering_rad;
  if (!out.speed_clamped && !out.steering_clamped) {
    out.status = CommandStatus::kAccepted;
    return out;
  }
  out.status = CommandStatus::kClamped;
  std::ostringstream msg;
  msg.imbue(std::locale::classic());  // messages read the same whatever the global locale
  msg << "clamped:";
  if (out.speed_clamped) {
    msg << " speed_mps " << requested.speed_mps << " -> " << v << " (limits [" << -model.max_reverse_speed_mps
        << ", " << model.max_speed_mps << "])";
  }
  if (out.steering_clamped) {
    msg << " steering_rad " << requested.steering_rad << " -> " << d << " (limit +/-" << model.max_steering_rad
        << ")";
  }
  out.message = msg.str();
  return out;
}

AckermannDrive::~AckermannDrive() = default;

}  // namespace rteb::hal
