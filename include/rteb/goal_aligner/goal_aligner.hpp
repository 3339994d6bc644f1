#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "rteb/core/pose2.hpp"

namespace rteb {

/// Options of GoalAligner (paper section "Precise goal alignment").
struct GoalAlignerOptions {
  /// Turn the aligner off: the local goal is always the final goal once active.
  bool enabled = true;
  /// d_i: distance of the intermediate pose from the goal along its heading, metres (paper: 1.0).
  double intermediate_distance_m = 1.0;
  /// d_r: the robot switches to the final goal within this distance of the intermediate
  /// pose, metres (paper: 0.1).
  double switch_radius_m = 0.1;
  /// The aligner takes over the local goal within this distance of the final goal, metres.
  double activation_distance_m = 4.0;
  /// Put the intermediate pose ahead of the goal, so that the robot reverses into the goal.
  bool approach_in_reverse = false;
  /// A final goal that moves by more than this (metres, or radians in heading) from the goal
  /// the alignment started for restarts the alignment (so a goal that drifts a little every
  /// cycle restarts it once the drift adds up to this).
  double goal_change_tolerance = 1e-3;

  bool IsValid(std::string* why) const {
    auto fail = [why](const std::string& msg) {
      if (why) *why = "GoalAligner::Options: " + msg;
      return false;
    };
    if (!(std::isfinite(intermediate_distance_m) && intermediate_distance_m >= 0.0))
      return fail("intermediate_distance_m must be finite and >= 0");
    if (!(std::isfinite(switch_radius_m) && switch_radius_m > 0.0))
      return fail("switch_radius_m must be finite and > 0");
    if (!(std::isfinite(activation_distance_m) && activation_distance_m >= intermediate_distance_m))
      return fail("activation_distance_m must be finite and >= intermediate_distance_m");
    if (!(std::isfinite(goal_change_tolerance) && goal_change_tolerance > 0.0))
      return fail("goal_change_tolerance must be finite and > 0");
    return true;
  }
};

/// Precise goal alignment through an intermediate pose (paper section "Precise goal alignment";
/// docs/DESIGN.md section 7).
///
/// Far from the final goal the aligner is inactive and the local goal is whatever the planner
/// selects. Once the robot is within `activation_distance_m` of the final goal (x_g, y_g, φ_g),
/// the local goal becomes the intermediate pose
///   x_i = x_g − d_i cos φ_g,  y_i = y_g − d_i sin φ_g,  heading φ_g
/// (d_i = `intermediate_distance_m`; with `approach_in_reverse` the intermediate pose lies
/// d_i *ahead* of the goal, so the robot backs into it, as in parallel parking). When the robot
/// comes within d_r = `switch_radius_m` of the intermediate pose, the local goal becomes the
/// final goal and stays so until the goal changes or Reset() is called.
///
/// Thread-safety: not thread-safe (it keeps the phase between calls); use one per planner.
class GoalAligner {
 public:
  using Options = GoalAlignerOptions;

  /// Which local goal the aligner hands out.
  enum class Phase {
    /// Too far from the goal (or disabled): the planner's own local goal applies.
    kInactive,
    /// Heading for the intermediate pose.
    kIntermediate,
    /// Heading for the final goal.
    kFinal,
  };

  static const char* ToString(Phase p) {
    switch (p) {
      case Phase::kInactive:
        return "inactive";
      case Phase::kIntermediate:
        return "intermediate";
      case Phase::kFinal:
        return "final";
    }
    return "invalid";
  }

  /// What Update() decided.
  struct Decision {
    Phase phase = Phase::kInactive;
    /// The local goal to plan towards when phase != kInactive (the final goal otherwise).
    Pose2 local_goal;
  };

  /// Throws std::invalid_argument when `options` are not valid.
  explicit GoalAligner(const Options& options = Options()) : options_(options) {
    std::string why;
    if (!options_.IsValid(&why)) throw std::invalid_argument(why);
  }

  const Options& options() const { return options_; }
  Phase phase() const { return phase_; }

  /// The intermediate pose for a final goal.
  Pose2 IntermediatePose(const Pose2& goal) const {
    const double sign = options_.approach_in_reverse ? 1.0 : -1.0;
    return {goal.x() + sign * options_.intermediate_distance_m * std::cos(goal.theta()),
            goal.y() + sign * options_.intermediate_distance_m * std::sin(goal.theta()), goal.theta()};
  }

  /// Advances the phase for the robot's current pose and returns the local goal. Non-finite
  /// input leaves the phase unchanged and returns kInactive with the final goal.
  Decision Update(const Pose2& robot, const Pose2& final_goal) {
    if (!robot.IsFinite() || !final_goal.IsFinite()) return {Phase::kInactive, final_goal};
    const double tolerance = options_.goal_change_tolerance;
    if (has_goal_ && !WithinTolerance(final_goal, goal_, tolerance, tolerance)) {
      phase_ = Phase::kInactive;
    }
    // goal_ is the goal the current phase was entered for: it follows the final goal only while
    // no alignment runs, so that drift is measured from where the alignment started.
    if (phase_ == Phase::kInactive) goal_ = final_goal;
    has_goal_ = true;

    if (phase_ == Phase::kInactive && Distance(robot, final_goal) <= options_.activation_distance_m) {
      phase_ = options_.enabled && options_.intermediate_distance_m > 0.0 ? Phase::kIntermediate : Phase::kFinal;
    }
    if (phase_ == Phase::kIntermediate && Distance(robot, IntermediatePose(final_goal)) <= options_.switch_radius_m) {
      phase_ = Phase::kFinal;
    }
    switch (phase_) {
      case Phase::kIntermediate:
        return {phase_, IntermediatePose(final_goal)};
      case Phase::kFinal:
      case Phase::kInactive:
        break;
    }
    return {phase_, final_goal};
  }

  /// Forgets the phase (e.g. for a new route).
  void Reset() {
    phase_ = Phase::kInactive;
    has_goal_ = false;
  }

 private:
  Options options_;
  Phase phase_ = Phase::kInactive;
  Pose2 goal_;
  bool has_goal_ = false;
};

}  // namespace rteb
