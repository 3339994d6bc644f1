// Reeds–Shepp shortest paths (Reeds & Shepp 1990, section 8). The closed-form solutions below
// are written in the start frame with unit turning radius: the goal is (x, y, phi). Each base
// formula solves one word family with fixed letters and driving directions; the other words of
// the family follow from the symmetries of the paper's section 7:
//   time flip  (x, y, phi) -> (-x,  y, -phi): every segment is driven the other way;
//   reflection (x, y, phi) -> ( x, -y, -phi): left and right arcs swap;
//   backwards  (x, y, phi) -> (x cos phi + y sin phi, x sin phi - y cos phi, phi): the same
//              word driven in reverse order (for the families that are not their own reverse).
#include "rteb/hybrid_astar/reeds_shepp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "rteb/core/angle.hpp"
#include "rteb/hybrid_astar/arc.hpp"

namespace rteb {
namespace {

using Type = ReedsSheppSegmentType;
constexpr double kEps = 1e-10;
constexpr double kHalfPi = kPi / 2.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The goal as one formula sees it, (x, y, phi), with the centres of the goal's turning circles
// relative to the start's left one, where every formula starts: the left circle's centre
// (lx, ly) = (x - sin phi, y - 1 + cos phi) in polar form (lr, ltheta), the right one's
// (rx, ry) = (x + sin phi, y - 1 - cos phi) with its distance rr. ForEachWord computes them once
// per symmetric variant instead of in every formula (a time flip mirrors both centres in x,
// which keeps their distances), and with them the terms that depend on the distances alone:
// for lr >= 2, ls = sqrt(lr^2 - 4) and l_angle = atan2(ls, -2) (formula 8.9); for rr^2 >= 4,
// rs = sqrt(rr^2 - 4) (8.2, 8.11) and r_angle = atan2(2, rs) (8.2); for rr >= 2,
// r_normal = atan2(rx, -ry), the direction of (-ry, rx) (8.10), whose flip is its negative
// (atan2 is odd in its first argument). NaN where unused.
struct Frame {
  double phi;
  double lx, ly, lr, ltheta, ls, l_angle;
  double rx, ry, rr, rs, r_angle, r_normal;
};

// A word with unit turning radius: letters and signed lengths (radians for arcs).
struct UnitWord {
  std::array<ReedsSheppSegment, 5> seg{};
  int n = 0;
  void Push(Type type, double length) { seg[static_cast<std::size_t>(n++)] = {type, length}; }
};

// ---- Formula 8.1: L+ S+ L+ ----
bool LpSpLp(const Frame& f, UnitWord* w) {
  const double u = f.lr, t = f.ltheta;
  if (t < -kEps) return false;
  const double v = WrapAngle(f.phi - t);
  if (v < -kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kStraight, u);
  w->Push(Type::kLeft, v);
  return true;
}

// ---- Formula 8.2: L+ S+ R+ ----
bool LpSpRp(const Frame& f, UnitWord* w) {
  const double r1sq = f.rr * f.rr;
  if (r1sq < 4.0) return false;
  const double t1 = std::atan2(f.ry, f.rx);  // (only here, and after the test that needs only rr)
  const double u = f.rs;
  const double t = WrapAngle(t1 + f.r_angle);
  const double v = WrapAngle(t - f.phi);
  if (t < -kEps || v < -kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kStraight, u);
  w->Push(Type::kRight, v);
  return true;
}

// ---- Formula 8.3: L+ R- L (C|C|C and C|CC, the sign of the last arc free) ----
bool LpRmL(const Frame& f, UnitWord* w) {
  if (f.lr > 4.0) return false;
  const double u = -2.0 * std::asin(0.25 * f.lr);
  const double t = WrapAngle(f.ltheta + 0.5 * u + kPi);
  const double v = WrapAngle(f.phi - t + u);
  if (t < -kEps || u > kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kRight, u);
  w->Push(Type::kLeft, v);
  return true;
}

// The (tau, omega) pair shared by the CCCC formulas 8.7 and 8.8.
void TauOmega(double u, double v, double xi, double eta, double phi, double* tau, double* omega) {
  const double delta = WrapAngle(u - v);
  const double a = std::sin(u) - std::sin(delta);
  const double b = std::cos(u) - std::cos(delta) - 1.0;
  const double t1 = std::atan2(eta * a - xi * b, xi * a + eta * b);
  const double t2 = 2.0 * (std::cos(delta) - std::cos(v) - std::cos(u)) + 3.0;
  *tau = t2 < 0.0 ? WrapAngle(t1 + kPi) : WrapAngle(t1);
  *omega = WrapAngle(*tau - u + v - phi);
}

// ---- Formula 8.7: L+ R+u L-u R- (CCu|CuC) ----
bool LpRupLumRm(const Frame& f, UnitWord* w) {
  const double rho = 0.25 * (2.0 + f.rr);
  if (rho > 1.0) return false;
  const double u = std::acos(rho);
  double t, v;
  TauOmega(u, -u, f.rx, f.ry, f.phi, &t, &v);
  if (t < -kEps || v > kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kRight, u);
  w->Push(Type::kLeft, -u);
  w->Push(Type::kRight, v);
  return true;
}

// ---- Formula 8.8: L+ R-u L-u R+ (C|CuCu|C) ----
bool LpRumLumRp(const Frame& f, UnitWord* w) {
  const double rho = (20.0 - f.rx * f.rx - f.ry * f.ry) / 16.0;
  if (rho < 0.0 || rho > 1.0) return false;
  const double u = -std::acos(rho);
  if (u < -kHalfPi) return false;
  double t, v;
  TauOmega(u, u, f.rx, f.ry, f.phi, &t, &v);
  if (t < -kEps || v < -kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kRight, u);
  w->Push(Type::kLeft, u);
  w->Push(Type::kRight, v);
  return true;
}

// ---- Formula 8.9: L+ R-pi/2 S- L- (C|C pi/2 S C) ----
bool LpRmSmLm(const Frame& f, UnitWord* w) {
  const double rho = f.lr;
  if (rho < 2.0) return false;
  const double u = 2.0 - f.ls;
  const double t = WrapAngle(f.ltheta + f.l_angle);
  const double v = WrapAngle(f.phi - kHalfPi - t);
  if (t < -kEps || u > kEps || v > kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kRight, -kHalfPi);
  w->Push(Type::kStraight, u);
  w->Push(Type::kLeft, v);
  return true;
}

// ---- Formula 8.10: L+ R-pi/2 S- R- (C|C pi/2 S C) ----
bool LpRmSmRm(const Frame& f, UnitWord* w) {
  const double rho = f.rr;
  if (rho < 2.0) return false;
  const double t = f.r_normal;
  const double u = 2.0 - rho;
  const double v = WrapAngle(t + kHalfPi - f.phi);
  if (t < -kEps || u > kEps || v > kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kRight, -kHalfPi);
  w->Push(Type::kStraight, u);
  w->Push(Type::kRight, v);
  return true;
}

// ---- Formula 8.11: L+ R-pi/2 S- L-pi/2 R+ (C|C pi/2 S C pi/2|C) ----
bool LpRmSLmRp(const Frame& f, UnitWord* w) {
  const double xi = f.rx, eta = f.ry;
  const double rho = f.rr;
  if (rho < 2.0) return false;
  const double u = 4.0 - f.rs;
  if (u > kEps) return false;
  const double t = WrapAngle(std::atan2((4.0 - u) * xi - 2.0 * eta, -2.0 * xi + (u - 4.0) * eta));
  const double v = WrapAngle(t - f.phi);
  if (t < -kEps || v < -kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kRight, -kHalfPi);
  w->Push(Type::kStraight, u);
  w->Push(Type::kLeft, -kHalfPi);
  w->Push(Type::kRight, v);
  return true;
}

using Formula = bool (*)(const Frame&, UnitWord*);

struct FormulaEntry {
  Formula formula;
  bool also_backwards;  // the family is not its own reverse
};

constexpr std::array<FormulaEntry, 8> kFormulas = {{
    {LpSpLp, false},
    {LpSpRp, false},
    {LpRmL, true},
    {LpRupLumRm, false},
    {LpRumLumRp, false},
    {LpRmSmLm, true},
    {LpRmSmRm, true},
    {LpRmSLmRp, false},
}};

Type Mirror(Type t) {
  if (t == Type::kLeft) return Type::kRight;
  if (t == Type::kRight) return Type::kLeft;
  return t;
}

// Calls `visit(const UnitWord&)` for every solvable (formula, symmetry) combination.
template <typename Visitor>
void ForEachWord(double x, double y, double phi, Visitor&& visit) {
  const double sp = std::sin(phi), cp = std::cos(phi);
  const double xb = x * cp + y * sp, yb = x * sp - y * cp;
  // frames[backwards][flip][reflect]: the variant (qx, qy, qphi) = (+-bx, +-by, +-phi), whose
  // sin qphi is -sp when exactly one of flip and reflect is set (sin is odd, cos even, also in
  // floating point).
  Frame frames[2][2][2];
  for (int backwards = 0; backwards < 2; ++backwards) {
    const double bx = backwards ? xb : x, by = backwards ? yb : y;
    for (int reflect = 0; reflect < 2; ++reflect) {
      Frame& f = frames[backwards][0][reflect];
      const double qy = reflect ? -by : by, sin_q = reflect ? -sp : sp;
      f.phi = reflect ? -phi : phi;
      f.lx = bx - sin_q;
      f.ly = qy - 1.0 + cp;
      f.rx = bx + sin_q;
      f.ry = qy - 1.0 - cp;
      f.lr = std::hypot(f.lx, f.ly);
      f.rr = std::hypot(f.rx, f.ry);
      f.ltheta = std::atan2(f.ly, f.lx);
      f.ls = f.l_angle = f.rs = f.r_angle = f.r_normal = kNaN;
      if (f.lr >= 2.0) {
        f.ls = std::sqrt(f.lr * f.lr - 4.0);
        f.l_angle = std::atan2(f.ls, -2.0);
      }
      if (f.rr * f.rr >= 4.0) {
        f.rs = std::sqrt(f.rr * f.rr - 4.0);
        if (!backwards) f.r_angle = std::atan2(2.0, f.rs);  // (8.2 has no backwards variant)
      }
      if (f.rr >= 2.0) f.r_normal = std::atan2(f.rx, -f.ry);
      // The time flip negates qx and sin qphi, hence lx and rx (exactly) and qphi; hypot ignores
      // signs, so the distances and the terms of the distances stay, and atan2 is odd in its
      // first argument.
      Frame& flipped = frames[backwards][1][reflect];
      flipped = f;
      flipped.phi = -f.phi;
      flipped.lx = -f.lx;
      flipped.rx = -f.rx;
      flipped.ltheta = std::atan2(flipped.ly, flipped.lx);
      flipped.r_normal = -f.r_normal;
    }
  }
  for (const FormulaEntry& entry : kFormulas) {
    for (int backwards = 0; backwards < (entry.also_backwards ? 2 : 1); ++backwards) {
      for (int flip = 0; flip < 2; ++flip) {
        for (int reflect = 0; reflect < 2; ++reflect) {
          UnitWord w;
          if (!entry.formula(frames[backwards][flip][reflect], &w)) continue;
          for (int i = 0; i < w.n; ++i) {
            auto& s = w.seg[static_cast<std::size_t>(i)];
            if (flip) s.length_m = -s.length_m;
            if (reflect) s.type = Mirror(s.type);
          }
          if (backwards) std::reverse(w.seg.begin(), w.seg.begin() + w.n);
          visit(w);
        }
      }
    }
  }
}

double UnitLength(const UnitWord& w) {
  double len = 0.0;
  for (int i = 0; i < w.n; ++i) len += std::abs(w.seg[static_cast<std::size_t>(i)].length_m);
  return len;
}

ReedsSheppPath ToPath(const UnitWord& w, double radius) {
  ReedsSheppPath p;
  p.num_segments = w.n;
  p.turning_radius_m = radius;
  for (int i = 0; i < w.n; ++i) {
    p.segments[static_cast<std::size_t>(i)] = {w.seg[static_cast<std::size_t>(i)].type,
                                               w.seg[static_cast<std::size_t>(i)].length_m * radius};
  }
  p.length_m = UnitLength(w) * radius;
  return p;
}

// The goal in the start frame, scaled to unit turning radius.
void Normalise(const Pose2& from, const Pose2& to, double radius, double* x, double* y, double* phi) {
  const Eigen::Vector2d local = from.InverseTransform(to.position());
  *x = local.x() / radius;
  *y = local.y() / radius;
  *phi = AngleDiff(to.theta(), from.theta());
}

}  // namespace

const char* ToString(ReedsSheppSegmentType type) {
  switch (type) {
    case ReedsSheppSegmentType::kLeft: return "L";
    case ReedsSheppSegmentType::kStraight: return "S";
    case ReedsSheppSegmentType::kRight: return "R";
  }
  return "?";
}

std::string ReedsSheppPath::Word() const {
  std::string word;
  for (int i = 0; i < num_segments; ++i) {
    const auto& s = segments[static_cast<std::size_t>(i)];
    if (std::abs(s.length_m) < 1e-9) continue;
    word += ToString(s.type);
    word += s.length_m > 0.0 ? '+' : '-';
  }
  return word;
}

int ReedsSheppPath::DirectionChanges() const {
  int changes = 0, last = 0;
  for (int i = 0; i < num_segments; ++i) {
    const double len = segments[static_cast<std::size_t>(i)].length_m;
    if (std::abs(len) < 1e-9) continue;
    const int dir = len > 0.0 ? 1 : -1;
    if (last != 0 && dir != last) ++changes;
    last = dir;
  }
  return changes;
}

double ReedsSheppPath::Curvature(int i) const {
  switch (segments[static_cast<std::size_t>(i)].type) {
    case ReedsSheppSegmentType::kLeft: return 1.0 / turning_radius_m;
    case ReedsSheppSegmentType::kRight: return -1.0 / turning_radius_m;
    case ReedsSheppSegmentType::kStraight: return 0.0;
  }
  return 0.0;
}

ReedsShepp::ReedsShepp(double turning_radius_m) : radius_(turning_radius_m) {
  if (!(std::isfinite(turning_radius_m) && turning_radius_m > 0.0))
    throw std::invalid_argument("ReedsShepp: turning_radius_m must be finite and > 0");
}

ReedsSheppPath ReedsShepp::Shortest(const Pose2& from, const Pose2& to) const {
  if (!from.IsFinite() || !to.IsFinite()) {
    ReedsSheppPath invalid;
    invalid.length_m = std::numeric_limits<double>::infinity();
    invalid.turning_radius_m = radius_;
    return invalid;
  }
  double x, y, phi;
  Normalise(from, to, radius_, &x, &y, &phi);
  UnitWord best;
  double best_len = std::numeric_limits<double>::infinity();
  ForEachWord(x, y, phi, [&](const UnitWord& w) {
    const double len = UnitLength(w);
    if (len < best_len) {
      best_len = len;
      best = w;
    }
  });
  return ToPath(best, radius_);
}

double ReedsShepp::Distance(const Pose2& from, const Pose2& to) const {
  if (!from.IsFinite() || !to.IsFinite()) return std::numeric_limits<double>::infinity();
  double x, y, phi;
  Normalise(from, to, radius_, &x, &y, &phi);
  double best_len = std::numeric_limits<double>::infinity();
  ForEachWord(x, y, phi, [&](const UnitWord& w) { best_len = std::min(best_len, UnitLength(w)); });
  return best_len * radius_;
}

std::vector<ReedsSheppPath> ReedsShepp::AllPaths(const Pose2& from, const Pose2& to) const {
  std::vector<ReedsSheppPath> paths;
  if (!from.IsFinite() || !to.IsFinite()) return paths;
  double x, y, phi;
  Normalise(from, to, radius_, &x, &y, &phi);
  ForEachWord(x, y, phi, [&](const UnitWord& w) { paths.push_back(ToPath(w, radius_)); });
  return paths;
}

Pose2 ReedsShepp::PoseAt(const Pose2& from, const ReedsSheppPath& path, double distance_m) {
  Pose2 pose = from;
  double remaining = std::max(distance_m, 0.0);
  for (int i = 0; i < path.num_segments; ++i) {
    const double len = path.segments[static_cast<std::size_t>(i)].length_m;
    const double take = std::min(std::abs(len), remaining);
    pose = PropagateArc(pose, path.Curvature(i), len >= 0.0 ? take : -take);
    remaining -= take;
    if (remaining <= 0.0) break;
  }
  return pose;
}

Pose2 ReedsShepp::EndPose(const Pose2& from, const ReedsSheppPath& path) {
  Pose2 pose = from;
  for (int i = 0; i < path.num_segments; ++i)
    pose = PropagateArc(pose, path.Curvature(i), path.segments[static_cast<std::size_t>(i)].length_m);
  return pose;
}

void ReedsShepp::Sample(const Pose2& from, const ReedsSheppPath& path, double spacing_m, bool include_start,
                        std::vector<PathPose>* out) {
  const double spacing = spacing_m > 0.0 ? spacing_m : 0.1;
  Pose2 seg_start = from;
  bool first = true;
  Direction last_dir = Direction::kForward;
  for (int i = 0; i < path.num_segments; ++i) {
    const double len = path.segments[static_cast<std::size_t>(i)].length_m;
    if (std::abs(len) < 1e-9) continue;
    const Direction dir = len > 0.0 ? Direction::kForward : Direction::kReverse;
    const double kappa = path.Curvature(i);
    if (first) {
      if (include_start) out->push_back({seg_start, dir});
      first = false;
    } else {
      // The pose that ends the previous segment leaves along this one.
      out->back().direction = dir;
    }
    const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(len) / spacing - 1e-9)));
    for (int k = 1; k <= steps; ++k)
      out->push_back({PropagateArc(seg_start, kappa, len * k / steps), dir});
    seg_start = PropagateArc(seg_start, kappa, len);
    last_dir = dir;
  }
  // A path without any motion: its end pose is the start pose.
  if (first) out->push_back({from, last_dir});
}

}  // namespace rteb
