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
// (lx, ly) = (x - sin phi, y - 1 + cos phi) at distance lr, the right one's
// (rx, ry) = (x + sin phi, y - 1 - cos phi) at distance rr. ForEachWord computes them once per
// symmetric variant instead of in every formula (a time flip mirrors both centres in x, which
// keeps their distances). The terms that cost an atan2 or a square root are computed when a
// formula first asks for them (most formulas are ruled out by their lower bounds first):
// ltheta = atan2(ly, lx); for lr >= 2, ls = sqrt(lr^2 - 4) and l_angle = atan2(ls, -2)
// (formula 8.9); for rr^2 >= 4, rs = sqrt(rr^2 - 4) (8.2, 8.11) and r_angle = atan2(2, rs) (8.2);
// for rr >= 2, r_normal = atan2(rx, -ry), the direction of (-ry, rx) (8.10). The terms of the
// distances alone are the unflipped variant's (`base`), and a flip's r_normal is the negative of
// its base's (atan2 is odd in its first argument). NaN where undefined.
class Frame {
 public:
  double phi = 0.0;
  double lx = 0.0, ly = 0.0, lr = 0.0;
  double rx = 0.0, ry = 0.0, rr = 0.0;

  // The variant itself, or the unflipped one whose distance terms it shares (flip sets negate).
  void SetBase(Frame* base, bool flipped) {
    base_ = base;
    flipped_ = flipped;
  }
  double LTheta() {
    if (std::isnan(ltheta_)) ltheta_ = std::atan2(ly, lx);
    return ltheta_;
  }
  double Ls() { return base_->LTerms(), base_->ls_; }
  double LAngle() { return base_->LTerms(), base_->l_angle_; }
  double Rs() {
    Frame& b = *base_;
    if (!b.rs_done_) {
      b.rs_done_ = true;
      if (b.rr * b.rr >= 4.0) b.rs_ = std::sqrt(b.rr * b.rr - 4.0);
    }
    return b.rs_;
  }
  double RAngle() {
    Frame& b = *base_;
    if (std::isnan(b.r_angle_)) b.r_angle_ = std::atan2(2.0, Rs());
    return b.r_angle_;
  }
  double RNormal() {
    Frame& b = *base_;
    if (!b.r_normal_done_) {
      b.r_normal_done_ = true;
      if (b.rr >= 2.0) b.r_normal_ = std::atan2(b.rx, -b.ry);
    }
    return flipped_ ? -b.r_normal_ : b.r_normal_;
  }

 private:
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  void LTerms() {
    if (l_done_) return;
    l_done_ = true;
    if (lr >= 2.0) {
      ls_ = std::sqrt(lr * lr - 4.0);
      l_angle_ = std::atan2(ls_, -2.0);
    }
  }
  Frame* base_ = this;
  bool flipped_ = false;
  double ltheta_ = kUnset;
  bool l_done_ = false, rs_done_ = false, r_normal_done_ = false;
  double ls_ = kUnset, l_angle_ = kUnset, rs_ = kUnset, r_angle_ = kUnset, r_normal_ = kUnset;
};

// A word with unit turning radius: letters and signed lengths (radians for arcs).
struct UnitWord {
  std::array<ReedsSheppSegment, 5> seg{};
  int n = 0;
  void Push(Type type, double length) { seg[static_cast<std::size_t>(n++)] = {type, length}; }
};

// Each formula first compares a lower bound on its word's length with `limit`, the shortest
// length found so far, and gives up when the word cannot be shorter: the bound is |the straight
// or fixed parts| + |wrap(the heading change the free arcs must make)| (two arcs whose signed
// lengths sum, or differ, to that change modulo 2 pi are together at least that long), less
// kBoundSlack for the rounding of the word's own terms (~1e-15). A word that is not tried is then
// no shorter than the one found, so the shortest word found is the same, bit for bit.
constexpr double kBoundSlack = 1e-9;
bool CannotBeat(double bound, double limit) { return bound - kBoundSlack >= limit; }

// ---- Formula 8.1: L+ S+ L+ ----
bool LpSpLp(Frame& f, double limit, UnitWord* w) {
  if (CannotBeat(f.lr + std::abs(WrapAngle(f.phi)), limit)) return false;  // t + v = phi
  const double u = f.lr, t = f.LTheta();
  if (t < -kEps) return false;
  const double v = WrapAngle(f.phi - t);
  if (v < -kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kStraight, u);
  w->Push(Type::kLeft, v);
  return true;
}

// ---- Formula 8.2: L+ S+ R+ ----
bool LpSpRp(Frame& f, double limit, UnitWord* w) {
  const double r1sq = f.rr * f.rr;
  if (r1sq < 4.0) return false;
  const double u = f.Rs();
  if (CannotBeat(u + std::abs(WrapAngle(f.phi)), limit)) return false;  // t - v = phi
  const double t1 = std::atan2(f.ry, f.rx);  // (only here, and after the tests that need only rr)
  const double t = WrapAngle(t1 + f.RAngle());
  const double v = WrapAngle(t - f.phi);
  if (t < -kEps || v < -kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kStraight, u);
  w->Push(Type::kRight, v);
  return true;
}

// ---- Formula 8.3: L+ R- L (C|C|C and C|CC, the sign of the last arc free) ----
bool LpRmL(Frame& f, double limit, UnitWord* w) {
  if (f.lr > 4.0) return false;
  const double u = -2.0 * std::asin(0.25 * f.lr);
  if (CannotBeat(std::abs(u) + std::abs(WrapAngle(f.phi + u)), limit)) return false;  // t + v = phi + u
  const double t = WrapAngle(f.LTheta() + 0.5 * u + kPi);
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
bool LpRupLumRm(Frame& f, double limit, UnitWord* w) {
  const double rho = 0.25 * (2.0 + f.rr);
  if (rho > 1.0) return false;
  const double u = std::acos(rho);
  if (CannotBeat(2.0 * std::abs(u) + std::abs(WrapAngle(2.0 * u + f.phi)), limit)) return false;  // t - v = 2u + phi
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
bool LpRumLumRp(Frame& f, double limit, UnitWord* w) {
  const double rho = (20.0 - f.rx * f.rx - f.ry * f.ry) / 16.0;
  if (rho < 0.0 || rho > 1.0) return false;
  const double u = -std::acos(rho);
  if (u < -kHalfPi) return false;
  if (CannotBeat(2.0 * std::abs(u) + std::abs(WrapAngle(f.phi)), limit)) return false;  // t - v = phi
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
bool LpRmSmLm(Frame& f, double limit, UnitWord* w) {
  const double rho = f.lr;
  if (rho < 2.0) return false;
  const double u = 2.0 - f.Ls();
  if (CannotBeat(kHalfPi + std::abs(u) + std::abs(WrapAngle(f.phi - kHalfPi)), limit)) return false;  // t + v = phi - pi/2
  const double t = WrapAngle(f.LTheta() + f.LAngle());
  const double v = WrapAngle(f.phi - kHalfPi - t);
  if (t < -kEps || u > kEps || v > kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kRight, -kHalfPi);
  w->Push(Type::kStraight, u);
  w->Push(Type::kLeft, v);
  return true;
}

// ---- Formula 8.10: L+ R-pi/2 S- R- (C|C pi/2 S C) ----
bool LpRmSmRm(Frame& f, double limit, UnitWord* w) {
  const double rho = f.rr;
  if (rho < 2.0) return false;
  const double u = 2.0 - rho;
  if (CannotBeat(kHalfPi + std::abs(u) + std::abs(WrapAngle(f.phi - kHalfPi)), limit)) return false;  // t - v = phi - pi/2
  const double t = f.RNormal();
  const double v = WrapAngle(t + kHalfPi - f.phi);
  if (t < -kEps || u > kEps || v > kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kRight, -kHalfPi);
  w->Push(Type::kStraight, u);
  w->Push(Type::kRight, v);
  return true;
}

// ---- Formula 8.11: L+ R-pi/2 S- L-pi/2 R+ (C|C pi/2 S C pi/2|C) ----
bool LpRmSLmRp(Frame& f, double limit, UnitWord* w) {
  const double xi = f.rx, eta = f.ry;
  const double rho = f.rr;
  if (rho < 2.0) return false;
  const double u = 4.0 - f.Rs();
  if (u > kEps) return false;
  if (CannotBeat(kPi + std::abs(u) + std::abs(WrapAngle(f.phi)), limit)) return false;  // t - v = phi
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

using Formula = bool (*)(Frame&, double, UnitWord*);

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

// Calls `visit(const UnitWord&)` for every solvable (formula, symmetry) combination that could
// be shorter than `limit()` (+infinity: every one), in a fixed order.
template <typename Limit, typename Visitor>
void ForEachWord(double x, double y, double phi, Limit&& limit, Visitor&& visit) {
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
      // The time flip negates qx and sin qphi, hence lx and rx (exactly) and qphi; hypot ignores
      // signs, so the distances and the terms of the distances stay.
      Frame& flipped = frames[backwards][1][reflect];
      flipped = f;
      flipped.phi = -f.phi;
      flipped.lx = -f.lx;
      flipped.rx = -f.rx;
      flipped.SetBase(&f, true);
    }
  }
  for (const FormulaEntry& entry : kFormulas) {
    for (int backwards = 0; backwards < (entry.also_backwards ? 2 : 1); ++backwards) {
      for (int flip = 0; flip < 2; ++flip) {
        for (int reflect = 0; reflect < 2; ++reflect) {
          UnitWord w;
          if (!entry.formula(frames[backwards][flip][reflect], limit(), &w)) continue;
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
  ForEachWord(x, y, phi, [&best_len] { return best_len; }, [&](const UnitWord& w) {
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
  ForEachWord(x, y, phi, [&best_len] { return best_len; },
              [&](const UnitWord& w) { best_len = std::min(best_len, UnitLength(w)); });
  return best_len * radius_;
}

std::vector<ReedsSheppPath> ReedsShepp::AllPaths(const Pose2& from, const Pose2& to) const {
  std::vector<ReedsSheppPath> paths;
  if (!from.IsFinite() || !to.IsFinite()) return paths;
  double x, y, phi;
  Normalise(from, to, radius_, &x, &y, &phi);
  ForEachWord(x, y, phi, [] { return std::numeric_limits<double>::infinity(); },
              [&](const UnitWord& w) { paths.push_back(ToPath(w, radius_)); });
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
