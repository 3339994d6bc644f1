#pragma once

// The cost terms of the timed elastic band as Ceres cost functions with analytic Jacobians
// (private to rteb::teb; tests/teb/cost_terms_test.cpp checks every Jacobian against central
// differences). Each term is one small object. Parameter blocks: a pose is 3 doubles
// (x m, y m, theta rad), a time interval 1 double (s). Jacobians are row-major per block; Ceres
// passes a null block pointer for constant blocks (the fixed start and goal), which every term
// honours.
//
// Errors follow TEB (Rösmann et al. 2012/2013/2017): hinge penalties with a margin epsilon, each
// residual scaled by sqrt(weight) so that the cost 1/2 r^2 is weight/2 * error^2 (g2o's
// weight * error^2 up to the common factor 1/2). docs/teb.md lists them all.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/sized_cost_function.h>

#include "rteb/core/angle.hpp"
#include "rteb/core/field2d.hpp"
#include "rteb/core/footprint.hpp"

namespace rteb {
namespace teb_internal {

/// Values the terms read at evaluation time and the optimiser changes between solves without
/// rebuilding the problem.
struct CostContext {
  /// Clearance field (distance to the nearest obstacle, metres); not owned.
  const Field2D* clearance = nullptr;
  /// Multiplies the obstacle weight (weight_adapt_factor^outer_iteration).
  double obstacle_weight_scale = 1.0;
  /// Multiplies min_obstacle_dist and inflation_dist (TebRequest::obstacle_margin_scale).
  double obstacle_margin_scale = 1.0;
  /// Robot velocity at the start: signed speed m/s, yaw rate rad/s.
  double start_v = 0.0;
  double start_omega = 0.0;
  /// Velocity wanted at the goal.
  double goal_v = 0.0;
  double goal_omega = 0.0;
  /// Identifies the clearance values the obstacle terms remember (ClearanceMemo); the optimiser
  /// changes it whenever the field may have changed (every Optimize call), which forgets them.
  std::uint64_t field_generation = 1;
};

/// The clearance F the field returned at a point q. The field is a distance (1-Lipschitz, up to
/// kLipschitzMargin for interpolated maps), so F(p) >= F(q) - |p - q| anywhere: an obstacle
/// term can tell without a query that a circle which moved a little since its last query is
/// still clear of its penalty bands, where the hinge and its slope would be 0 anyway. Line
/// searches evaluate the band many times at nearby points, so most queries are saved.
struct ClearanceMemo {
  double x = 0.0;
  double y = 0.0;
  double value = 0.0;
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
  bool has_gradient = false;
  std::uint64_t generation = 0;  // 0: empty

  /// True when the remembered value proves F(px, py) > above, i.e. value - |p - q| > above
  /// (compared squared: no square root on the path every evaluation takes).
  bool Proves(double px, double py, double above, std::uint64_t current) const {
    if (generation != current) return false;
    const double slack = value - above;
    const double dx = px - x, dy = py - y;
    return slack > 0.0 && dx * dx + dy * dy < slack * slack;
  }
  void Store(double px, double py, double v, std::uint64_t current) {
    x = px;
    y = py;
    value = v;
    has_gradient = false;
    generation = current;
  }
  /// F(px, py) (and its gradient when `grad` is not null) from the field, or from the memo when
  /// it holds exactly this point: Ceres evaluates the point a line search ends at twice more
  /// (the candidate's cost, then its Jacobian), and the same query gives the same answer.
  double Query(const Field2D& field, double px, double py, Eigen::Vector2d* grad, std::uint64_t current) {
    if (generation == current && x == px && y == py && (has_gradient || !grad)) {
      if (grad) *grad = gradient;
      return value;
    }
    const double v = field.Evaluate(px, py, grad);
    Store(px, py, v, current);
    if (grad) {
      gradient = *grad;
      has_gradient = true;
    }
    return v;
  }
};

/// A hinge value and its slope d value / d x.
struct Hinge {
  double value = 0.0;
  double slope = 0.0;
};

/// The penalty of x outside [lo + eps, hi - eps] (TEB penaltyBoundToInterval). A margin never
/// moves a bound across zero, so that [0, hi] (no reversing) still admits slow forward motion.
inline Hinge BoundToInterval(double x, double lo, double hi, double eps) {
  double lo_eff = lo + eps, hi_eff = hi - eps;
  if (lo <= 0.0 && lo_eff > 0.0) lo_eff = 0.0;
  if (hi >= 0.0 && hi_eff < 0.0) hi_eff = 0.0;
  if (x < lo_eff) return {lo_eff - x, -1.0};
  if (x > hi_eff) return {x - hi_eff, 1.0};
  return {};
}

/// The penalty of x below a + eps (TEB penaltyBoundFromBelow).
inline Hinge BoundFromBelow(double x, double a, double eps) {
  if (x < a + eps) return {a + eps - x, -1.0};
  return {};
}

/// Smoothing of |d| (metres) so that its gradient exists at d = 0.
inline constexpr double kDistanceEpsilon = 1e-6;
/// Width of the smooth sign s(u) = u / sqrt(u^2 + c^2) of the motion along the heading, metres
/// (TEB uses a fast sigmoid of 100 u: the same scale).
inline constexpr double kSignScale = 0.01;

/// Signed speed and yaw rate of a segment (pose a -> pose b in dt) with their gradients with
/// respect to (x_a, y_a, theta_a, x_b, y_b, theta_b, dt).
struct SegmentMotion {
  double v = 0.0;
  double omega = 0.0;
  double u = 0.0;     // motion along heading a, metres
  double dist = 0.0;  // smoothed segment length, metres
  double dv[7] = {0, 0, 0, 0, 0, 0, 0};
  double domega[7] = {0, 0, 0, 0, 0, 0, 0};
};

/// cos and sin of the heading a pose had when last asked for: the terms of one evaluation share
/// them (a pure memo keyed by the value, so the results do not change). Not thread-safe: the
/// optimiser evaluates on one thread.
struct HeadingMemo {
  double theta = std::numeric_limits<double>::quiet_NaN();  // NaN never matches
  double c = 1.0;
  double s = 0.0;
};

/// cos and sin of theta, through `memo` when there is one.
inline void CosSin(double theta, HeadingMemo* memo, double* c, double* s) {
  if (!memo) {
    *c = std::cos(theta);
    *s = std::sin(theta);
    return;
  }
  if (!(memo->theta == theta)) {
    memo->theta = theta;
    memo->c = std::cos(theta);
    memo->s = std::sin(theta);
  }
  *c = memo->c;
  *s = memo->s;
}

/// The heading change Δθ = AngleDiff(θ_b, θ_a) of a segment and sin, cos of Δθ / 2, for the last
/// (θ_a, θ_b) asked for: the motion, kinematics and segment-obstacle terms share it, and a point
/// Ceres evaluates again finds it (a pure memo keyed by the values). Not thread-safe, as
/// HeadingMemo.
struct TurnMemo {
  double theta_a = std::numeric_limits<double>::quiet_NaN();  // NaN never matches
  double theta_b = 0.0;
  double dtheta = 0.0;
  double sin_half = 0.0;
  double cos_half = 1.0;
};

/// The turn of (theta_a, theta_b): through `memo` when there is one, else computed into `local`.
inline const TurnMemo& TurnOf(double theta_a, double theta_b, TurnMemo* memo, TurnMemo* local) {
  TurnMemo* t = memo ? memo : local;
  if (!memo || !(t->theta_a == theta_a && t->theta_b == theta_b)) {
    t->theta_a = theta_a;
    t->theta_b = theta_b;
    t->dtheta = AngleDiff(theta_b, theta_a);
    const double half = 0.5 * t->dtheta;
    t->sin_half = std::sin(half);
    t->cos_half = std::cos(half);
  }
  return *t;
}

inline SegmentMotion ComputeSegmentMotion(const double* a, const double* b, double dt, HeadingMemo* heading_a = nullptr,
                                          TurnMemo* turn = nullptr) {
  SegmentMotion m;
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  double ca, sa;
  CosSin(a[2], heading_a, &ca, &sa);
  m.dist = std::sqrt(dx * dx + dy * dy + kDistanceEpsilon * kDistanceEpsilon);
  m.u = dx * ca + dy * sa;
  const double den = std::sqrt(m.u * m.u + kSignScale * kSignScale);
  const double s = m.u / den;
  const double ds_du = kSignScale * kSignScale / (den * den * den);
  m.v = s * m.dist / dt;
  const double inv_dt = 1.0 / dt;
  const double k = ds_du * m.dist * inv_dt;  // d v / d u
  const double ks = s * inv_dt / m.dist;     // d v / d dx = k * ca + ks * dx
  m.dv[0] = -k * ca - ks * dx;
  m.dv[1] = -k * sa - ks * dy;
  m.dv[2] = k * (-dx * sa + dy * ca);
  m.dv[3] = k * ca + ks * dx;
  m.dv[4] = k * sa + ks * dy;
  m.dv[5] = 0.0;
  m.dv[6] = -m.v * inv_dt;
  TurnMemo local;
  const double dtheta = TurnOf(a[2], b[2], turn, &local).dtheta;
  m.omega = dtheta * inv_dt;
  m.domega[2] = -inv_dt;
  m.domega[5] = inv_dt;
  m.domega[6] = -m.omega * inv_dt;
  return m;
}

/// The motion of one segment for the last (pose a, pose b, dt) it was asked for: the velocity,
/// acceleration and boundary-acceleration terms of one evaluation share it (a pure memo keyed by
/// the values, so the results do not change). Not thread-safe, as HeadingMemo.
struct MotionMemo {
  double key[7] = {std::numeric_limits<double>::quiet_NaN(), 0, 0, 0, 0, 0, 0};  // NaN never matches
  SegmentMotion motion;
  HeadingMemo* heading_a = nullptr;  // the memo of pose a's heading, if any
  TurnMemo* turn = nullptr;          // the memo of the segment's turn, if any
};

/// ComputeSegmentMotion through `memo` when there is one, else into `local`.
inline const SegmentMotion& MotionOf(const double* a, const double* b, double dt, MotionMemo* memo,
                                     SegmentMotion* local) {
  if (!memo) {
    *local = ComputeSegmentMotion(a, b, dt);
    return *local;
  }
  const double key[7] = {a[0], a[1], a[2], b[0], b[1], b[2], dt};
  bool same = true;
  for (int k = 0; k < 7 && same; ++k) same = memo->key[k] == key[k];
  if (!same) {
    memo->motion = ComputeSegmentMotion(a, b, dt, memo->heading_a, memo->turn);
    std::copy(key, key + 7, memo->key);
  }
  return memo->motion;
}

/// Time optimality: r = sqrt(w) * Delta T. Block: dt.
class TimeOptimalCost final : public ceres::SizedCostFunction<1, 1> {
 public:
  explicit TimeOptimalCost(double weight) : sqrt_w_(std::sqrt(weight)) {}
  bool Evaluate(double const* const* p, double* r, double** j) const override {
    r[0] = sqrt_w_ * p[0][0];
    if (j && j[0]) j[0][0] = sqrt_w_;
    return true;
  }

 private:
  double sqrt_w_;
};

/// Speed within [-v_back, v_max] and yaw rate within [-omega_max, omega_max]:
/// r = (sqrt(w_v) h(v), sqrt(w_omega) h(omega)). Blocks: pose a, pose b, dt.
class VelocityCost final : public ceres::SizedCostFunction<2, 3, 3, 1> {
 public:
  VelocityCost(double weight_v, double weight_omega, double max_reverse_speed, double max_speed, double max_omega,
               double epsilon, MotionMemo* memo = nullptr)
      : sv_(std::sqrt(weight_v)), sw_(std::sqrt(weight_omega)), v_lo_(-max_reverse_speed), v_hi_(max_speed),
        w_max_(max_omega), eps_(epsilon), memo_(memo) {}
  bool Evaluate(double const* const* p, double* r, double** j) const override {
    SegmentMotion local;
    const SegmentMotion& m = MotionOf(p[0], p[1], p[2][0], memo_, &local);
    const Hinge hv = BoundToInterval(m.v, v_lo_, v_hi_, eps_);
    const Hinge hw = BoundToInterval(m.omega, -w_max_, w_max_, eps_);
    r[0] = sv_ * hv.value;
    r[1] = sw_ * hw.value;
    if (!j) return true;
    const double cv = sv_ * hv.slope, cw = sw_ * hw.slope;
    for (int blk = 0; blk < 2; ++blk) {
      if (!j[blk]) continue;
      for (int c = 0; c < 3; ++c) {
        j[blk][c] = cv * m.dv[3 * blk + c];
        j[blk][3 + c] = cw * m.domega[3 * blk + c];
      }
    }
    if (j[2]) {
      j[2][0] = cv * m.dv[6];
      j[2][1] = cw * m.domega[6];
    }
    return true;
  }

 private:
  double sv_, sw_, v_lo_, v_hi_, w_max_, eps_;
  MotionMemo* memo_;  // not owned; may be null
};

/// Longitudinal and yaw acceleration of two consecutive segments within their limits:
/// a = 2 (v_2 - v_1) / (dt_1 + dt_2), alpha likewise. Blocks: pose a, pose b, pose c, dt_1, dt_2.
class AccelerationCost final : public ceres::SizedCostFunction<2, 3, 3, 3, 1, 1> {
 public:
  AccelerationCost(double weight_a, double weight_alpha, double max_accel, double max_alpha, double epsilon,
                   MotionMemo* memo_1 = nullptr, MotionMemo* memo_2 = nullptr)
      : sa_(std::sqrt(weight_a)), sw_(std::sqrt(weight_alpha)), a_max_(max_accel), alpha_max_(max_alpha),
        eps_(epsilon), memo_1_(memo_1), memo_2_(memo_2) {}
  bool Evaluate(double const* const* p, double* r, double** j) const override {
    SegmentMotion local_1, local_2;
    const SegmentMotion& m1 = MotionOf(p[0], p[1], p[3][0], memo_1_, &local_1);
    const SegmentMotion& m2 = MotionOf(p[1], p[2], p[4][0], memo_2_, &local_2);
    const double total = p[3][0] + p[4][0];
    const double acc = 2.0 * (m2.v - m1.v) / total;
    const double alpha = 2.0 * (m2.omega - m1.omega) / total;
    const Hinge ha = BoundToInterval(acc, -a_max_, a_max_, eps_);
    const Hinge hw = BoundToInterval(alpha, -alpha_max_, alpha_max_, eps_);
    r[0] = sa_ * ha.value;
    r[1] = sw_ * hw.value;
    if (!j) return true;
    const double ca = sa_ * ha.slope * 2.0 / total, cw = sw_ * hw.slope * 2.0 / total;
    // Pose a: only segment 1. Pose b: end of 1, start of 2. Pose c: only segment 2.
    for (int c = 0; c < 3; ++c) {
      if (j[0]) {
        j[0][c] = -ca * m1.dv[c];
        j[0][3 + c] = -cw * m1.domega[c];
      }
      if (j[1]) {
        j[1][c] = ca * (m2.dv[c] - m1.dv[3 + c]);
        j[1][3 + c] = cw * (m2.domega[c] - m1.domega[3 + c]);
      }
      if (j[2]) {
        j[2][c] = ca * m2.dv[3 + c];
        j[2][3 + c] = cw * m2.domega[3 + c];
      }
    }
    // d acc / d dt_1 = -2 dv1/ddt1 / T - acc / T, d acc / d dt_2 = 2 dv2/ddt2 / T - acc / T.
    if (j[3]) {
      j[3][0] = sa_ * ha.slope * (-2.0 * m1.dv[6] - acc) / total;
      j[3][1] = sw_ * hw.slope * (-2.0 * m1.domega[6] - alpha) / total;
    }
    if (j[4]) {
      j[4][0] = sa_ * ha.slope * (2.0 * m2.dv[6] - acc) / total;
      j[4][1] = sw_ * hw.slope * (2.0 * m2.domega[6] - alpha) / total;
    }
    return true;
  }

 private:
  double sa_, sw_, a_max_, alpha_max_, eps_;
  MotionMemo* memo_1_;  // segments 1 and 2; not owned, may be null
  MotionMemo* memo_2_;
};

/// Acceleration of the first segment from the robot's velocity (at_start = true:
/// a = 2 (v - v_start) / dt) or of the last segment to the goal velocity (a = 2 (v_goal - v) /
/// dt). A segment's speed is its mean speed, reached at its middle, dt/2 after the start (or
/// before the goal), hence the factor 2 — TEB divides by dt, which lets the band leave and reach
/// standstill at twice the acceleration limit (docs/teb.md). The velocities are read from the
/// context. Blocks: pose a, pose b, dt.
class BoundaryAccelerationCost final : public ceres::SizedCostFunction<2, 3, 3, 1> {
 public:
  BoundaryAccelerationCost(bool at_start, const CostContext* context, double weight_a, double weight_alpha,
                           double max_accel, double max_alpha, double epsilon, MotionMemo* memo = nullptr)
      : at_start_(at_start), ctx_(context), sa_(std::sqrt(weight_a)), sw_(std::sqrt(weight_alpha)),
        a_max_(max_accel), alpha_max_(max_alpha), eps_(epsilon), memo_(memo) {}
  bool Evaluate(double const* const* p, double* r, double** j) const override {
    const double dt = p[2][0];
    SegmentMotion local;
    const SegmentMotion& m = MotionOf(p[0], p[1], dt, memo_, &local);
    const double factor = at_start_ ? 2.0 : -2.0;
    const double v_ref = at_start_ ? ctx_->start_v : ctx_->goal_v;
    const double w_ref = at_start_ ? ctx_->start_omega : ctx_->goal_omega;
    const double acc = factor * (m.v - v_ref) / dt;
    const double alpha = factor * (m.omega - w_ref) / dt;
    const Hinge ha = BoundToInterval(acc, -a_max_, a_max_, eps_);
    const Hinge hw = BoundToInterval(alpha, -alpha_max_, alpha_max_, eps_);
    r[0] = sa_ * ha.value;
    r[1] = sw_ * hw.value;
    if (!j) return true;
    const double ca = sa_ * ha.slope * factor / dt, cw = sw_ * hw.slope * factor / dt;
    for (int blk = 0; blk < 2; ++blk) {
      if (!j[blk]) continue;
      for (int c = 0; c < 3; ++c) {
        j[blk][c] = ca * m.dv[3 * blk + c];
        j[blk][3 + c] = cw * m.domega[3 * blk + c];
      }
    }
    if (j[2]) {
      j[2][0] = sa_ * ha.slope * (factor * m.dv[6] - acc) / dt;
      j[2][1] = sw_ * hw.slope * (factor * m.domega[6] - alpha) / dt;
    }
    return true;
  }

 private:
  bool at_start_;
  const CostContext* ctx_;
  double sa_, sw_, a_max_, alpha_max_, eps_;
  MotionMemo* memo_;  // not owned; may be null
};

/// Car-like kinematics (TEB EdgeKinematicsCarlike): r_0 = sqrt(w_nh) ((cos θa + cos θb) dy -
/// (sin θa + sin θb) dx), zero when both poses lie on a common arc; r_1 = sqrt(w_r) max(0,
/// rho_min - rho), rho = |d| / (2 |sin(Δθ/2)|) the radius of that arc (TEB's exact-arc-length
/// radius), metres. The radius error is scale-free: a short segment (a cusp) that turns too
/// sharply costs as much as a long one. Inactive (0) when |sin(Δθ/2)| < 1e-9 (straight).
/// Blocks: pose a, pose b.
class KinematicsCost final : public ceres::SizedCostFunction<2, 3, 3> {
 public:
  KinematicsCost(double weight_nh, double weight_radius, double min_turning_radius, HeadingMemo* heading_a = nullptr,
                 HeadingMemo* heading_b = nullptr, TurnMemo* turn = nullptr)
      : snh_(std::sqrt(weight_nh)), sr_(std::sqrt(weight_radius)), rho_min_(min_turning_radius),
        heading_a_(heading_a), heading_b_(heading_b), turn_(turn) {}
  bool Evaluate(double const* const* p, double* r, double** j) const override {
    const double* a = p[0];
    const double* b = p[1];
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    double ca, sa, cb, sb;
    CosSin(a[2], heading_a_, &ca, &sa);
    CosSin(b[2], heading_b_, &cb, &sb);
    r[0] = snh_ * ((ca + cb) * dy - (sa + sb) * dx);
    const double dist = std::sqrt(dx * dx + dy * dy + kDistanceEpsilon * kDistanceEpsilon);
    TurnMemo local;
    const TurnMemo& turn = TurnOf(a[2], b[2], turn_, &local);
    const double s_half = std::abs(turn.sin_half);
    const double rho = s_half > 1e-9 ? dist / (2.0 * s_half) : rho_min_;
    const bool active = s_half > 1e-9 && rho < rho_min_;
    r[1] = active ? sr_ * (rho_min_ - rho) : 0.0;
    if (!j) return true;
    // d rho / d dist = 1 / (2 |s|); d rho / d Δθ = -rho cot(Δθ/2) / 2 (the sign of Δθ cancels).
    const double drho_ddist = active ? 1.0 / (2.0 * s_half) : 0.0;
    const double drho_dtheta = active ? -0.5 * rho * turn.cos_half / turn.sin_half : 0.0;
    const double kd = -sr_ * drho_ddist / dist;  // d r_1 / d dx = kd * dx
    const double kt = -sr_ * drho_dtheta;        // d r_1 / d Δθ
    if (j[0]) {
      j[0][0] = snh_ * (sa + sb);
      j[0][1] = -snh_ * (ca + cb);
      j[0][2] = snh_ * (-sa * dy - ca * dx);
      j[0][3] = -kd * dx;
      j[0][4] = -kd * dy;
      j[0][5] = -kt;
    }
    if (j[1]) {
      j[1][0] = -snh_ * (sa + sb);
      j[1][1] = snh_ * (ca + cb);
      j[1][2] = snh_ * (-sb * dy - cb * dx);
      j[1][3] = kd * dx;
      j[1][4] = kd * dy;
      j[1][5] = kt;
    }
    return true;
  }

 private:
  double snh_, sr_, rho_min_;
  HeadingMemo* heading_a_;  // not owned; may be null
  HeadingMemo* heading_b_;
  TurnMemo* turn_;
};

/// Forward drive only (used when reversing is forbidden): r = sqrt(w) max(0, -u / |d|_s) with
/// u = d . heading_a the motion along the heading and |d|_s = sqrt(|d|^2 + c^2), c = 1 cm: the
/// cosine between motion and heading, so that short (bunched) segments cannot reverse cheaply.
/// Blocks: pose a, pose b.
class ForwardDriveCost final : public ceres::SizedCostFunction<1, 3, 3> {
 public:
  explicit ForwardDriveCost(double weight, HeadingMemo* heading_a = nullptr)
      : sw_(std::sqrt(weight)), heading_a_(heading_a) {}
  bool Evaluate(double const* const* p, double* r, double** j) const override {
    const double* a = p[0];
    const double* b = p[1];
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    double ca, sa;
    CosSin(a[2], heading_a_, &ca, &sa);
    const double u = dx * ca + dy * sa;
    const double ds = std::sqrt(dx * dx + dy * dy + kForwardScale * kForwardScale);
    const bool active = u < 0.0;
    r[0] = active ? -sw_ * u / ds : 0.0;
    if (!j) return true;
    // d(-u/ds)/dq = -(du/dq ds - u dds/dq) / ds^2, dds/d(dx) = dx / ds.
    const double k1 = active ? -sw_ / ds : 0.0;                 // times du/dq
    const double k2 = active ? sw_ * u / (ds * ds * ds) : 0.0;  // times d(dx or dy) component
    if (j[0]) {
      j[0][0] = k1 * (-ca) + k2 * (-dx);
      j[0][1] = k1 * (-sa) + k2 * (-dy);
      j[0][2] = k1 * (-dx * sa + dy * ca);
    }
    if (j[1]) {
      j[1][0] = k1 * ca + k2 * dx;
      j[1][1] = k1 * sa + k2 * dy;
      j[1][2] = 0.0;
    }
    return true;
  }

 private:
  static constexpr double kForwardScale = 0.01;
  double sw_;
  HeadingMemo* heading_a_;  // not owned; may be null
};

/// How far a footprint circle reaches from the pose: max_k |o_k| + r_k, metres.
inline double CirclesReach(const std::vector<Circle>& circles) {
  double reach = 0.0;
  for (const Circle& c : circles) reach = std::max(reach, c.center_m.norm() + c.radius_m);
  return reach;
}
/// Slack for fields that are only nearly 1-Lipschitz (an interpolated distance map), metres.
inline constexpr double kLipschitzMargin = 0.05;

/// The obstacle and inflation penalties of one circle with clearance d, folded into one row.
/// TEB gives each its own row, r_o = sqrt(w_o) h_o(d) and r_i = sqrt(w_i) h_i(d) with the hinges
/// h_o = max(0, min_dist + eps - d) and h_i = max(0, infl_dist - d). Both depend on d alone, so
/// their Jacobian rows are multiples of the same gradient of d, and the single row with slope
/// -sqrt(W), W = the sum of the active weights, and residual (w_o h_o + w_i h_i) / sqrt(W) has
/// the same gradient J^T r and the same Gauss-Newton matrix J^T J: Levenberg-Marquardt steps and
/// line searches are the same, with fewer rows for Ceres to check and multiply. The row carries
/// all of the cost but `correction` = w_o w_i (h_o - h_i)^2 / (2 W) when both hinges are active
/// (0 otherwise); there h_o - h_i = min_dist + eps - infl_dist is a constant, so the correction
/// has no derivative and goes into a row with a zero Jacobian (CompactCost).
struct ObstacleRow {
  double residual = 0.0;
  double slope = 0.0;  // d residual / d d
  double correction = 0.0;
};
inline ObstacleRow FoldedObstacleRow(double d, double w_obs, double w_infl, double min_dist, double infl_dist,
                                     double eps) {
  const Hinge ho = BoundFromBelow(d, min_dist, eps);
  const Hinge hi = BoundFromBelow(d, infl_dist, 0.0);
  const double wo = ho.value > 0.0 ? w_obs : 0.0, wi = hi.value > 0.0 ? w_infl : 0.0;
  const double w = wo + wi;
  ObstacleRow row;
  if (!(w > 0.0)) return row;
  const double sqrt_w = std::sqrt(w);
  row.residual = (wo * ho.value + wi * hi.value) / sqrt_w;
  row.slope = -sqrt_w;
  if (wo > 0.0 && wi > 0.0) {
    const double gap = ho.value - hi.value;
    row.correction = 0.5 * wo * wi * gap * gap / w;
  }
  return row;
}

/// A term whose rows carry its gradient and Gauss-Newton matrix, and all of its cost but a
/// part C >= 0 that does not change with the parameters wherever it is not 0 (FoldedObstacleRow).
/// Its last residual is sqrt(2 C) with a zero Jacobian, so that 1/2 |r|^2 is the whole cost; a
/// StackedCost adds the C of all its such terms into one shared row instead.
class CompactCost : public ceres::CostFunction {
 public:
  /// Writes every row but the last and adds C to *correction.
  virtual bool EvaluateRows(double const* const* p, double* r, double** j, double* correction) const = 0;
  bool Evaluate(double const* const* p, double* r, double** j) const final {
    double correction = 0.0;
    if (!EvaluateRows(p, r, j, &correction)) return false;
    const int last = num_residuals() - 1;
    r[last] = std::sqrt(2.0 * correction);
    const std::vector<int32_t>& sizes = parameter_block_sizes();
    for (std::size_t b = 0; j && b < sizes.size(); ++b)
      if (j[b])
        std::fill(j[b] + static_cast<std::size_t>(last) * sizes[b], j[b] + static_cast<std::size_t>(last + 1) * sizes[b],
                  0.0);
    return true;
  }
};

/// Obstacle clearance of the footprint's covering circles at one pose (TEB EdgeObstacle plus
/// EdgeInflatedObstacle): for circle k at offset o_k along the heading with radius r_k, the
/// clearance is d_k = F(x + o_k cos θ, y + o_k sin θ) - r_k with F the clearance field, and the
/// cost w_obs * scale / 2 max(0, min_dist + eps - d_k)^2 + w_infl / 2 max(0, infl_dist - d_k)^2,
/// one row per circle (FoldedObstacleRow) and a last correction row. Block: the pose.
class ObstacleCost final : public CompactCost {
 public:
  ObstacleCost(const CostContext* context, std::vector<Circle> circles, double weight_obstacle,
               double weight_inflation, double min_dist, double infl_dist, double epsilon,
               HeadingMemo* heading = nullptr)
      : ctx_(context), circles_(std::move(circles)), w_obs_(weight_obstacle), w_infl_(weight_inflation),
        min_dist_(min_dist), infl_dist_(infl_dist), eps_(epsilon), heading_(heading) {
    set_num_residuals(static_cast<int>(circles_.size()) + 1);
    mutable_parameter_block_sizes()->push_back(3);
  }
  bool EvaluateRows(double const* const* p, double* r, double** j, double* correction) const override {
    const double* s = p[0];
    const Field2D& field = *ctx_->clearance;
    const std::uint64_t gen = ctx_->field_generation;
    const bool need_grad = j && j[0];
    const std::size_t nc = circles_.size();
    // No circle can be within the penalty bands: the field is a distance, so a circle at offset
    // o sees at least F(x, y) - |o|. Remembered values answer without a query when they can.
    const double min_dist = min_dist_ * ctx_->obstacle_margin_scale;
    const double infl_dist = infl_dist_ * ctx_->obstacle_margin_scale;
    const double clear_above = std::max(min_dist + eps_, infl_dist) + kLipschitzMargin;
    double c, sn;
    CosSin(s[2], heading_, &c, &sn);
    // Clear when every circle's remembered clearance proves it, or else the centre's.
    bool clear = true;
    for (std::size_t k = 0; k < nc && clear; ++k) {
      const double o = circles_[k].center_m.x();
      clear = memo_[1 + k].Proves(s[0] + o * c, s[1] + o * sn, clear_above + circles_[k].radius_m, gen);
    }
    if (!clear)
      clear = memo_[0].Proves(s[0], s[1], clear_above + reach_, gen) ||
              memo_[0].Query(field, s[0], s[1], nullptr, gen) - reach_ > clear_above;
    if (clear) {
      std::fill(r, r + nc, 0.0);
      if (need_grad) std::fill(j[0], j[0] + 3 * nc, 0.0);
      return true;
    }
    const double w_obs = w_obs_ * ctx_->obstacle_weight_scale;
    Eigen::Vector2d grad;
    for (std::size_t k = 0; k < nc; ++k) {
      const double o = circles_[k].center_m.x();
      const double px = s[0] + o * c, py = s[1] + o * sn;
      double* row = need_grad ? j[0] + 3 * k : nullptr;
      ClearanceMemo& memo = memo_[1 + k];
      if (memo.Proves(px, py, clear_above + circles_[k].radius_m, gen)) {
        r[k] = 0.0;  // both hinges inactive
        if (row) std::fill(row, row + 3, 0.0);
        continue;
      }
      const double f = memo.Query(field, px, py, need_grad ? &grad : nullptr, gen);
      const ObstacleRow h = FoldedObstacleRow(f - circles_[k].radius_m, w_obs, w_infl_, min_dist, infl_dist, eps_);
      r[k] = h.residual;
      *correction += h.correction;
      if (row) {
        row[0] = h.slope * grad.x();
        row[1] = h.slope * grad.y();
        row[2] = h.slope * (grad.x() * (-o * sn) + grad.y() * (o * c));
      }
    }
    return true;
  }

 private:
  const CostContext* ctx_;
  std::vector<Circle> circles_;
  double w_obs_, w_infl_, min_dist_, infl_dist_, eps_;
  double reach_ = CirclesReach(circles_);
  HeadingMemo* heading_;  // not owned; may be null
  // The pose's centre, then each circle (not thread-safe: the optimiser solves on one thread).
  mutable std::vector<ClearanceMemo> memo_ = std::vector<ClearanceMemo>(circles_.size() + 1);
};

/// The same clearance cost at `samples` poses interpolated between two consecutive poses
/// (fractions t = 1/(samples+1), ..., samples/(samples+1); position linear, heading
/// θ_a + t Δθ), so that a segment cannot cut through an obstacle between its poses: one row per
/// sample and circle, then the correction row. Blocks: pose a, pose b.
class SegmentObstacleCost final : public CompactCost {
 public:
  SegmentObstacleCost(const CostContext* context, std::vector<Circle> circles, int samples, double weight_obstacle,
                      double weight_inflation, double min_dist, double infl_dist, double epsilon,
                      TurnMemo* turn = nullptr)
      : ctx_(context), circles_(std::move(circles)), samples_(samples), w_obs_(weight_obstacle),
        w_infl_(weight_inflation), min_dist_(min_dist), infl_dist_(infl_dist), eps_(epsilon), turn_(turn) {
    set_num_residuals(static_cast<int>(circles_.size()) * samples_ + 1);
    mutable_parameter_block_sizes()->push_back(3);
    mutable_parameter_block_sizes()->push_back(3);
  }
  bool EvaluateRows(double const* const* p, double* r, double** j, double* correction) const override {
    const double* a = p[0];
    const double* b = p[1];
    TurnMemo local;
    const double dtheta = TurnOf(a[2], b[2], turn_, &local).dtheta;
    const double w_obs = w_obs_ * ctx_->obstacle_weight_scale;
    const Field2D& field = *ctx_->clearance;
    const std::uint64_t gen = ctx_->field_generation;
    const std::size_t nc = circles_.size();
    const bool need_grad = j && (j[0] || j[1]);
    const double min_dist = min_dist_ * ctx_->obstacle_margin_scale;
    const double infl_dist = infl_dist_ * ctx_->obstacle_margin_scale;
    const double clear_above = std::max(min_dist + eps_, infl_dist) + kLipschitzMargin;
    auto zero_rows = [&](std::size_t row0, std::size_t rows) {
      std::fill(r + row0, r + row0 + rows, 0.0);
      for (int q = 0; q < 2; ++q)
        if (j && j[q]) std::fill(j[q] + 3 * row0, j[q] + 3 * (row0 + rows), 0.0);
    };
    Eigen::Vector2d grad;
    for (int i = 0; i < samples_; ++i) {
      const double t = static_cast<double>(i + 1) / (samples_ + 1);
      const double x = a[0] + t * (b[0] - a[0]), y = a[1] + t * (b[1] - a[1]);
      ClearanceMemo* memo = &memo_[static_cast<std::size_t>(i) * (nc + 1)];
      double c, sn;
      CosSin(a[2] + t * dtheta, &sample_heading_[static_cast<std::size_t>(i)], &c, &sn);
      // Clear when every circle's remembered clearance proves it, or else the centre's.
      bool clear = true;
      for (std::size_t k = 0; k < nc && clear; ++k) {
        const double o = circles_[k].center_m.x();
        clear = memo[1 + k].Proves(x + o * c, y + o * sn, clear_above + circles_[k].radius_m, gen);
      }
      if (!clear)
        clear = memo[0].Proves(x, y, clear_above + reach_, gen) ||
                memo[0].Query(field, x, y, nullptr, gen) - reach_ > clear_above;
      if (clear) {
        zero_rows(static_cast<std::size_t>(i) * nc, nc);
        continue;
      }
      for (std::size_t k = 0; k < nc; ++k) {
        const double o = circles_[k].center_m.x();
        const double px = x + o * c, py = y + o * sn;
        const std::size_t row = static_cast<std::size_t>(i) * nc + k;
        if (memo[1 + k].Proves(px, py, clear_above + circles_[k].radius_m, gen)) {
          zero_rows(row, 1);  // both hinges inactive
          continue;
        }
        const double f = memo[1 + k].Query(field, px, py, need_grad ? &grad : nullptr, gen);
        const ObstacleRow h =
            FoldedObstacleRow(f - circles_[k].radius_m, w_obs, w_infl_, min_dist, infl_dist, eps_);
        r[row] = h.residual;
        *correction += h.correction;
        if (!need_grad) continue;
        const double gx = h.slope * grad.x(), gy = h.slope * grad.y();
        const double gt = h.slope * (grad.x() * (-o * sn) + grad.y() * (o * c));
        if (j[0]) {
          j[0][3 * row + 0] = (1.0 - t) * gx;
          j[0][3 * row + 1] = (1.0 - t) * gy;
          j[0][3 * row + 2] = (1.0 - t) * gt;
        }
        if (j[1]) {
          j[1][3 * row + 0] = t * gx;
          j[1][3 * row + 1] = t * gy;
          j[1][3 * row + 2] = t * gt;
        }
      }
    }
    return true;
  }

 private:
  const CostContext* ctx_;
  std::vector<Circle> circles_;
  int samples_;
  double w_obs_, w_infl_, min_dist_, infl_dist_, eps_;
  TurnMemo* turn_;  // not owned; may be null
  double reach_ = CirclesReach(circles_);
  // Per sample: its centre, then each circle (not thread-safe, as ObstacleCost's).
  mutable std::vector<ClearanceMemo> memo_ =
      std::vector<ClearanceMemo>(static_cast<std::size_t>(samples_) * (circles_.size() + 1));
  // Per sample: cos and sin of its heading (the same values at a re-evaluated point).
  mutable std::vector<HeadingMemo> sample_heading_ = std::vector<HeadingMemo>(static_cast<std::size_t>(samples_));
};

/// Attraction to a via-point: r = sqrt(w) (x - x_v, y - y_v). Block: the pose.
class ViaPointCost final : public ceres::SizedCostFunction<2, 3> {
 public:
  ViaPointCost(double weight, double x_m, double y_m) : sw_(std::sqrt(weight)), x_(x_m), y_(y_m) {}
  bool Evaluate(double const* const* p, double* r, double** j) const override {
    r[0] = sw_ * (p[0][0] - x_);
    r[1] = sw_ * (p[0][1] - y_);
    if (j && j[0]) {
      j[0][0] = sw_;
      j[0][1] = 0.0;
      j[0][2] = 0.0;
      j[0][3] = 0.0;
      j[0][4] = sw_;
      j[0][5] = 0.0;
    }
    return true;
  }

 private:
  double sw_, x_, y_;
};

/// Shortest path: r = sqrt(w) |d|. Blocks: pose a, pose b.
class ShortestPathCost final : public ceres::SizedCostFunction<1, 3, 3> {
 public:
  explicit ShortestPathCost(double weight) : sw_(std::sqrt(weight)) {}
  bool Evaluate(double const* const* p, double* r, double** j) const override {
    const double dx = p[1][0] - p[0][0], dy = p[1][1] - p[0][1];
    const double dist = std::sqrt(dx * dx + dy * dy + kDistanceEpsilon * kDistanceEpsilon);
    r[0] = sw_ * dist;
    if (!j) return true;
    if (j[0]) {
      j[0][0] = -sw_ * dx / dist;
      j[0][1] = -sw_ * dy / dist;
      j[0][2] = 0.0;
    }
    if (j[1]) {
      j[1][0] = sw_ * dx / dist;
      j[1][1] = sw_ * dy / dist;
      j[1][2] = 0.0;
    }
    return true;
  }

 private:
  double sw_;
};

/// Several terms over (subsets of) the same parameter blocks stacked into one residual block:
/// fewer, larger blocks cost Ceres less per evaluation than many tiny ones, while each term
/// stays a small object of its own. Term t maps its parameter block k onto the stacked block
/// blocks[k]; its residuals occupy the next rows. The correction rows of CompactCost terms are
/// added into one last row. Takes ownership of the terms.
class StackedCost final : public ceres::CostFunction {
 public:
  /// `block_sizes`: sizes of the stacked cost's parameter blocks.
  explicit StackedCost(std::vector<int> block_sizes) {
    *mutable_parameter_block_sizes() = std::move(block_sizes);
    set_num_residuals(0);
  }
  /// Adds a term whose parameter block k is the stacked block blocks[k].
  void Add(ceres::CostFunction* term, std::vector<int> blocks) {
    const auto* compact = dynamic_cast<const CompactCost*>(term);
    const int row = num_residuals() - (correction_row_ ? 1 : 0);
    const int rows = term->num_residuals() - (compact ? 1 : 0);
    terms_.push_back({std::unique_ptr<ceres::CostFunction>(term), compact, std::move(blocks), row, rows});
    correction_row_ = correction_row_ || compact;
    set_num_residuals(row + rows + (correction_row_ ? 1 : 0));
    UpdateZeroRuns();
  }
  bool Evaluate(double const* const* p, double* r, double** j) const override {
    const std::vector<int32_t>& sizes = parameter_block_sizes();
    const int rows = num_residuals();
    if (j) {
      // Every term writes all of its rows of its blocks; the rest of the Jacobian is 0.
      for (const ZeroRun& z : zero_runs_) {
        const auto b = static_cast<std::size_t>(z.block);
        if (j[b])
          std::fill(j[b] + static_cast<std::size_t>(z.row) * sizes[b],
                    j[b] + static_cast<std::size_t>(z.row + z.rows) * sizes[b], 0.0);
      }
    }
    const double* tp[kMaxBlocks];
    double* tj[kMaxBlocks];
    double correction = 0.0;
    for (const Term& t : terms_) {
      for (std::size_t k = 0; k < t.blocks.size(); ++k) {
        const int b = t.blocks[k];
        tp[k] = p[b];
        tj[k] = j && j[b] ? j[b] + static_cast<std::size_t>(t.row) * sizes[b] : nullptr;
      }
      const bool ok = t.compact ? t.compact->EvaluateRows(tp, r + t.row, j ? tj : nullptr, &correction)
                                : t.cost->Evaluate(tp, r + t.row, j ? tj : nullptr);
      if (!ok) return false;
    }
    if (correction_row_) r[rows - 1] = std::sqrt(2.0 * correction);  // its Jacobian row stays 0
    return true;
  }

 private:
  static constexpr std::size_t kMaxBlocks = 8;
  struct Term {
    std::unique_ptr<ceres::CostFunction> cost;
    const CompactCost* compact;  // the same term when it is a CompactCost, else null
    std::vector<int> blocks;
    int row;
    int rows;  // rows in the stack (a compact term's correction row goes into the shared one)
  };
  // Rows [row, row + rows) of stacked block `block` that no term writes.
  struct ZeroRun {
    int block;
    int row;
    int rows;
  };
  void UpdateZeroRuns() {
    zero_runs_.clear();
    const int n = num_residuals();
    for (int b = 0; b < static_cast<int>(parameter_block_sizes().size()); ++b) {
      std::vector<bool> written(static_cast<std::size_t>(n), false);
      for (const Term& t : terms_)
        if (std::find(t.blocks.begin(), t.blocks.end(), b) != t.blocks.end())
          std::fill(written.begin() + t.row, written.begin() + t.row + t.rows, true);
      for (int i = 0; i < n;) {
        if (written[static_cast<std::size_t>(i)]) {
          ++i;
          continue;
        }
        int e = i;
        while (e < n && !written[static_cast<std::size_t>(e)]) ++e;
        zero_runs_.push_back({b, i, e - i});
        i = e;
      }
    }
  }
  std::vector<Term> terms_;
  std::vector<ZeroRun> zero_runs_;
  bool correction_row_ = false;
};

}  // namespace teb_internal
}  // namespace rteb
