#include "rteb/teb/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rteb/core/angle.hpp"
#include "rteb/core/collision.hpp"

namespace rteb {
namespace {

// Absolute slack on the speed limits (m/s), so that a forbidden reverse gear tolerates
// numerical noise but no real backward motion.
constexpr double kSpeedSlackMps = 0.01;
// Shorter segments are not tested for sideways motion: their direction is noise.
constexpr double kMinNonHolonomicChordM = 0.01;

FeasibilityReport Fail(FeasibilityStatus status, int segment, const std::string& why, FeasibilityReport r) {
  r.status = status;
  r.segment = segment;
  r.why = why;
  return r;
}

// The index of the last pose when poses 0..last are extended, one segment at a time, until they
// cover `length_m` of band length (or the band ends); `last` itself when length_m <= 0.
int ExtendToLength(const TimedElasticBand& band, int last, double length_m) {
  if (length_m <= 0.0) return last;
  double length = 0.0;
  for (int i = 0; i < last; ++i) length += band.SegmentLength(i);
  while (last < band.PoseCount() - 1 && length < length_m) {
    length += band.SegmentLength(last);
    ++last;
  }
  return last;
}

// Empty when the footprint is free at poses interpolated along segment i (from a to b, turning
// by dtheta); otherwise where it collides.
std::string SegmentCollision(const TimedElasticBand& band, const OccupancyGrid& grid, const TebOptions& o, int i,
                             const Pose2& a, const Pose2& b, double dtheta, FeasibilityReport* report) {
  const FeasibilityOptions& f = o.feasibility;
  const double len = band.SegmentLength(i);
  const int steps = std::max({1, static_cast<int>(std::ceil(len / f.interpolation_step_m)),
                              static_cast<int>(std::ceil(std::abs(dtheta) / f.interpolation_step_rad))});
  for (int k = 0; k < steps; ++k) {
    const Pose2 p = InterpolatePose(a, b, static_cast<double>(k) / steps);
    ++report->collision_checks;
    if (FootprintCollides(grid, o.footprint, p, f.collision_policy)) {
      std::ostringstream os;
      os << "segment " << i << " collides at " << p;
      return os.str();
    }
  }
  return std::string();
}

}  // namespace

FeasibilityReport CheckFeasibility(const TimedElasticBand& band, const OccupancyGrid& grid, const TebOptions& o) {
  FeasibilityReport report;
  const FeasibilityOptions& f = o.feasibility;
  if (band.PoseCount() < 2) return Fail(FeasibilityStatus::kInvalidInput, -1, "the band has fewer than 2 poses", report);
  if (grid.empty()) return Fail(FeasibilityStatus::kInvalidInput, -1, "the grid is empty", report);
  for (int i = 0; i < band.PoseCount(); ++i) {
    const auto& p = band.pose_state(i);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      return Fail(FeasibilityStatus::kNonFinite, std::min(i, band.SegmentCount() - 1),
                  "pose " + std::to_string(i) + " is not finite", report);
  }
  for (int i = 0; i < band.SegmentCount(); ++i) {
    if (!std::isfinite(band.dt(i)))
      return Fail(FeasibilityStatus::kNonFinite, i, "time interval " + std::to_string(i) + " is not finite", report);
    if (!(band.dt(i) > 0.0))
      return Fail(FeasibilityStatus::kNonPositiveTime, i, "time interval " + std::to_string(i) + " is <= 0", report);
  }

  // The checked part: poses 0..last; beyond it, up to collision_lookahead_m, poses
  // 0..last_collision are collision-checked only.
  const int last = ExtendToLength(band, std::min(band.PoseCount() - 1, f.check_poses - 1), f.lookahead_m);
  const int last_collision = ExtendToLength(band, last, f.collision_lookahead_m);
  report.checked_poses = last_collision + 1;

  const AckermannModel& m = o.model;
  const double v_hi = m.max_speed_mps * (1.0 + f.velocity_tolerance) + kSpeedSlackMps;
  const double v_lo = -m.max_reverse_speed_mps * (1.0 + f.velocity_tolerance) - kSpeedSlackMps;
  const double rho_lo = m.MinTurningRadius() * (1.0 - f.turning_radius_tolerance);
  for (int i = 0; i < last_collision; ++i) {
    const Pose2 a = band.pose(i), b = band.pose(i + 1);
    const double dtheta = AngleDiff(b.theta(), a.theta());
    if (i >= last) {
      const std::string why = SegmentCollision(band, grid, o, i, a, b, dtheta, &report);
      if (!why.empty()) return Fail(FeasibilityStatus::kCollision, i, why, report);
      continue;
    }
    const double v = band.SegmentSpeed(i);
    if (v > v_hi || v < v_lo) {
      std::ostringstream os;
      os << "segment " << i << " speed " << v << " m/s outside [" << v_lo << ", " << v_hi << "]";
      return Fail(FeasibilityStatus::kVelocityLimit, i, os.str(), report);
    }
    if (f.check_turning_radius && std::abs(dtheta) > 1e-6) {
      const double rho = band.SegmentTurningRadius(i);
      if (rho < rho_lo) {
        std::ostringstream os;
        os << "segment " << i << " turning radius " << rho << " m below " << rho_lo << " m";
        return Fail(FeasibilityStatus::kTurningRadius, i, os.str(), report);
      }
    }
    const Eigen::Vector2d chord = b.position() - a.position();
    if (chord.norm() > kMinNonHolonomicChordM) {
      // The chord's angle from the mean heading, forwards or backwards (a reversing car's
      // chord points against its heading).
      const double off = std::abs(AngleDiff(std::atan2(chord.y(), chord.x()), a.theta() + 0.5 * dtheta));
      const double sideways = std::min(off, kPi - off);
      if (sideways > f.nonholonomic_tolerance_rad) {
        std::ostringstream os;
        os << "segment " << i << " moves " << sideways << " rad sideways of its heading (limit "
           << f.nonholonomic_tolerance_rad << ")";
        return Fail(FeasibilityStatus::kNonHolonomic, i, os.str(), report);
      }
    }
    const std::string why = SegmentCollision(band, grid, o, i, a, b, dtheta, &report);
    if (!why.empty()) return Fail(FeasibilityStatus::kCollision, i, why, report);
  }
  ++report.collision_checks;
  if (FootprintCollides(grid, o.footprint, band.pose(last_collision), f.collision_policy)) {
    std::ostringstream os;
    os << "pose " << last_collision << " collides at " << band.pose(last_collision);
    return Fail(FeasibilityStatus::kCollision, std::max(last_collision - 1, 0), os.str(), report);
  }
  report.status = FeasibilityStatus::kFeasible;
  report.why.clear();
  return report;
}

}  // namespace rteb
