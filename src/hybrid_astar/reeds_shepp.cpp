// Reeds–Shepp shortest paths. Reeds and Shepp (1990) showed that a shortest path of a car
// with turning radius 1 that drives both ways is one of 48 words of arcs (C) and straights (S)
// in at most five pieces; their section 8 lists which families, and the symmetries of their
// section 7 give every word of a family from one base word:
//   time flip  (x, y, phi) -> (-x,  y, -phi): every piece is driven the other way;
//   reflection (x, y, phi) -> ( x, -y, -phi): left and right arcs swap;
//   backwards  (x, y, phi) -> (x cos phi + y sin phi, x sin phi - y cos phi, phi): the same
//              word driven in reverse order (for the families that are not their own reverse).
// The base words are solved here from the geometry of the turning circles ("centre chains",
// below), in the start frame with unit radius: the start is the origin with heading 0, the goal
// (x, y, phi).
//
// Centre chains. Write e(a) = (cos a, sin a) and n(a) = (sin a, -cos a) = e(a - pi/2). A car at
// position p with heading a turns left about p - n(a) and right about p + n(a). While it drives
// an arc, the centre of its turn stays put; a straight of signed length s at heading a moves it
// by s e(a); a switch from a left to a right turn at heading a moves it by +2 n(a), from right to
// left by -2 n(a). A left arc of signed length t turns the heading by +t, a right one by -t. So a
// word is a chain of centre moves from the start's left centre (0, 1) to the goal's left centre
// (x - sin phi, y + cos phi) or right centre (x + sin phi, y - cos phi): with
//   D_L = goal left centre - start left centre  = (x - sin phi, y - 1 + cos phi),
//   D_R = goal right centre - start left centre = (x + sin phi, y - 1 - cos phi),
// each base word below writes D_L or D_R as its chain and solves that for its pieces.
#include "rteb/hybrid_astar/reeds_shepp.hpp"

#include <algorithm>
#include <array>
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

// One symmetric variant of the goal: its heading, and the chains' two targets D_L and D_R with
// their lengths and directions (computed once per variant, shared by every base word).
struct Chains {
  double phi;
  double lx, ly, l_len, l_dir;  // D_L
  double rx, ry, r_len, r_dir;  // D_R
};

// A word with unit turning radius: letters and signed lengths (radians for arcs).
struct UnitWord {
  std::array<ReedsSheppSegment, 5> seg{};
  int n = 0;
  void Push(Type type, double length) { seg[static_cast<std::size_t>(n++)] = {type, length}; }
};

// Each base word: true (and the word) when its pieces have the signs the word prescribes.
// Angles come back wrapped to (-pi, pi], so an arc is at most half a turn.

// L+ S+ L+: D_L = s e(t). The straight points along D_L.
bool ArcStraightArcSameSide(const Chains& c, UnitWord* w) {
  const double t = c.l_dir, s = c.l_len, v = WrapAngle(c.phi - t);
  if (t < -kEps || v < -kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kStraight, s);
  w->Push(Type::kLeft, v);
  return true;
}

// L+ S+ R+: D_R = s e(t) + 2 n(t), so |D_R|^2 = s^2 + 4, and in the frame of e(t) D_R is (s, -2):
// t = dir(D_R) + atan2(2, s). The right arc then turns the heading from t down to phi.
bool ArcStraightArcOtherSide(const Chains& c, UnitWord* w) {
  const double sq = c.r_len * c.r_len - 4.0;
  if (sq < 0.0) return false;
  const double s = std::sqrt(sq);
  const double t = WrapAngle(c.r_dir + std::atan2(2.0, s));
  const double v = WrapAngle(t - c.phi);
  if (t < -kEps || v < -kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kStraight, s);
  w->Push(Type::kRight, v);
  return true;
}

// L+ R- L (C|C|C and C|CC: the last arc either way): the right turn's centre lies 2 from both
// left centres, D_L = 2 n(t) - 2 n(t - u). The two unit vectors n(t) and -n(t - u) sum to D_L / 2,
// so they lie at +-b about dir(D_L) with cos b = |D_L| / 4; the backward middle arc is the branch
// n(t) = e(dir(D_L) + b), i.e. t = dir(D_L) + pi/2 + b, and then u = 2b - pi (<= 0).
bool ThreeArcs(const Chains& c, UnitWord* w) {
  if (c.l_len > 4.0) return false;
  const double b = std::acos(0.25 * c.l_len);
  const double t = WrapAngle(c.l_dir + kHalfPi + b);
  const double u = 2.0 * b - kPi;
  const double v = WrapAngle(c.phi - t + u);
  if (t < -kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kRight, u);
  w->Push(Type::kLeft, v);
  return true;
}

// L+ R+u L-u R- (CCu|CuC): headings t, t - u, t - 2u, so D_R = 2 (n(t) - n(t - u) + n(t - 2u))
// = 2 (2 cos u - 1) n(t - u). The paper's branch 2 cos u - 1 = |D_R| / 2 (u in [0, pi/3]) gives
// n(t - u) = D_R / |D_R|: t = dir(D_R) + pi/2 + u. The last arc ends at phi = t - 2u - v.
bool FourArcsFirstPairForward(const Chains& c, UnitWord* w) {
  const double cos_u = 0.25 * (2.0 + c.r_len);
  if (cos_u > 1.0) return false;
  const double u = std::acos(cos_u);
  const double t = WrapAngle(c.r_dir + kHalfPi + u);
  const double v = WrapAngle(t - 2.0 * u - c.phi);
  if (t < -kEps || v > kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kRight, u);
  w->Push(Type::kLeft, -u);
  w->Push(Type::kRight, v);
  return true;
}

// L+ R-u L-u R+ (C|CuCu|C, u <= 0): headings t, t - u, t, so D_R = 4 n(t) - 2 n(t - u)
// = 2 n(t) (2 - e^{-iu}) as complex numbers: |D_R|^2 = 4 (5 - 4 cos u), and
// dir(D_R) = t - pi/2 + atan2(sin u, 2 - cos u). The paper keeps u in [-pi/2, 0].
bool FourArcsMiddlePairBackward(const Chains& c, UnitWord* w) {
  const double cos_u = (20.0 - c.r_len * c.r_len) / 16.0;
  if (cos_u < 0.0 || cos_u > 1.0) return false;
  const double sin_u = -std::sqrt(std::max(0.0, 1.0 - cos_u * cos_u));
  const double u = std::atan2(sin_u, cos_u);
  const double t = WrapAngle(c.r_dir + kHalfPi - std::atan2(sin_u, 2.0 - cos_u));
  const double v = WrapAngle(t - c.phi);
  if (t < -kEps || v < -kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kRight, u);
  w->Push(Type::kLeft, u);
  w->Push(Type::kRight, v);
  return true;
}

// L+ R-(pi/2) S- L- (C|C(pi/2)SC): after the quarter turn backwards the heading is
// h = t + pi/2, and D_L = 2 n(t) + s e(h) - 2 n(h) = (s - 2) e(h) + 2 e(h + pi/2) (n(t) = -e(h)):
// (s - 2)^2 = |D_L|^2 - 4 with s <= 0, and dir(D_L) = h + atan2(2, s - 2).
bool ArcQuarterStraightArcSameSide(const Chains& c, UnitWord* w) {
  const double sq = c.l_len * c.l_len - 4.0;
  if (sq < 0.0) return false;
  const double s = 2.0 - std::sqrt(sq);
  if (s > kEps) return false;
  const double h = c.l_dir - std::atan2(2.0, s - 2.0);
  const double t = WrapAngle(h - kHalfPi);
  const double v = WrapAngle(c.phi - h);
  if (t < -kEps || v > kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kRight, -kHalfPi);
  w->Push(Type::kStraight, s);
  w->Push(Type::kLeft, v);
  return true;
}

// L+ R-(pi/2) S- R- (C|C(pi/2)SC, ending on the right circle): the straight moves the right
// centre itself, D_R = 2 n(t) + s e(h) = (s - 2) e(h) with h = t + pi/2: s = 2 - |D_R| <= 0 and
// e(h) points against D_R.
bool ArcQuarterStraightArcOtherSide(const Chains& c, UnitWord* w) {
  if (c.r_len < 2.0) return false;
  const double s = 2.0 - c.r_len;
  const double h = c.r_dir + kPi;
  const double t = WrapAngle(h - kHalfPi);
  const double v = WrapAngle(h - c.phi);
  if (t < -kEps || s > kEps || v > kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kRight, -kHalfPi);
  w->Push(Type::kStraight, s);
  w->Push(Type::kRight, v);
  return true;
}

// L+ R-(pi/2) S- L-(pi/2) R+ (C|C(pi/2)SC(pi/2)|C): headings t, t + pi/2 (the straight), t, t - v,
// so D_R = 2 n(t) + s e(t + pi/2) - 2 n(t + pi/2) + 2 n(t) = (4 - s) n(t) - 2 e(t): with s <= 0,
// (4 - s)^2 = |D_R|^2 - 4, and in the frame of e(t) D_R is (-2, s - 4).
bool ArcQuarterStraightQuarterArc(const Chains& c, UnitWord* w) {
  const double sq = c.r_len * c.r_len - 4.0;
  if (sq < 0.0) return false;
  const double s = 4.0 - std::sqrt(sq);
  if (s > kEps) return false;
  const double t = WrapAngle(c.r_dir - std::atan2(s - 4.0, -2.0));
  const double v = WrapAngle(t - c.phi);
  if (t < -kEps || v < -kEps) return false;
  w->Push(Type::kLeft, t);
  w->Push(Type::kRight, -kHalfPi);
  w->Push(Type::kStraight, s);
  w->Push(Type::kLeft, -kHalfPi);
  w->Push(Type::kRight, v);
  return true;
}

using BaseWord = bool (*)(const Chains&, UnitWord*);

struct BaseWordEntry {
  BaseWord solve;
  bool also_backwards;  // the family is not its own reverse
};

constexpr std::array<BaseWordEntry, 8> kBaseWords = {{
    {ArcStraightArcSameSide, false},
    {ArcStraightArcOtherSide, false},
    {ThreeArcs, true},
    {FourArcsFirstPairForward, false},
    {FourArcsMiddlePairBackward, false},
    {ArcQuarterStraightArcSameSide, true},
    {ArcQuarterStraightArcOtherSide, true},
    {ArcQuarterStraightQuarterArc, false},
}};

Type Mirror(Type t) {
  if (t == Type::kLeft) return Type::kRight;
  if (t == Type::kRight) return Type::kLeft;
  return t;
}

// The chains of the goal variant (x, y, phi), given sin phi and cos phi.
Chains ChainsOf(double x, double y, double phi, double sp, double cp) {
  Chains c;
  c.phi = phi;
  c.lx = x - sp;
  c.ly = y - 1.0 + cp;
  c.rx = x + sp;
  c.ry = y - 1.0 - cp;
  c.l_len = std::hypot(c.lx, c.ly);
  c.r_len = std::hypot(c.rx, c.ry);
  c.l_dir = std::atan2(c.ly, c.lx);
  c.r_dir = std::atan2(c.ry, c.rx);
  return c;
}

// Calls `visit(const UnitWord&)` for every solvable (base word, symmetry) combination until a
// call returns true; returns whether one did. The backwards variants' chains are made when the
// first family that needs them comes (a search that stops before never pays for them).
template <typename Visitor>
bool ForEachWordUntil(double x, double y, double phi, Visitor&& visit) {
  const double sp = std::sin(phi), cp = std::cos(phi);
  // chains[backwards][flip][reflect]: the variant (+-bx, +-by, +-phi), whose sin is -sp when
  // reflected (sin is odd, cos even, also in floating point). A time flip mirrors both targets in
  // x: their lengths stay, only their directions are taken again.
  Chains chains[2][2][2];
  auto make_chains = [&](int backwards) {
    const double bx = backwards ? x * cp + y * sp : x, by = backwards ? x * sp - y * cp : y;
    for (int reflect = 0; reflect < 2; ++reflect) {
      Chains& c = chains[backwards][0][reflect];
      c = ChainsOf(bx, reflect ? -by : by, reflect ? -phi : phi, reflect ? -sp : sp, cp);
      Chains& f = chains[backwards][1][reflect];
      f = c;
      f.phi = -c.phi;
      f.lx = -c.lx;
      f.rx = -c.rx;
      f.l_dir = std::atan2(f.ly, f.lx);
      f.r_dir = std::atan2(f.ry, f.rx);
    }
  };
  make_chains(0);
  bool have_backwards = false;
  for (const BaseWordEntry& entry : kBaseWords) {
    if (entry.also_backwards && !have_backwards) {
      make_chains(1);
      have_backwards = true;
    }
    for (int backwards = 0; backwards < (entry.also_backwards ? 2 : 1); ++backwards) {
      for (int flip = 0; flip < 2; ++flip) {
        for (int reflect = 0; reflect < 2; ++reflect) {
          UnitWord w;
          if (!entry.solve(chains[backwards][flip][reflect], &w)) continue;
          for (int i = 0; i < w.n; ++i) {
            auto& seg = w.seg[static_cast<std::size_t>(i)];
            if (flip) seg.length_m = -seg.length_m;
            if (reflect) seg.type = Mirror(seg.type);
          }
          if (backwards) std::reverse(w.seg.begin(), w.seg.begin() + w.n);
          if (visit(w)) return true;
        }
      }
    }
  }
  return false;
}

// Calls `visit(const UnitWord&)` for every solvable (base word, symmetry) combination.
template <typename Visitor>
void ForEachWord(double x, double y, double phi, Visitor&& visit) {
  ForEachWordUntil(x, y, phi, [&](const UnitWord& w) {
    visit(w);
    return false;
  });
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
  bool within;
  return ShortestUnlessWithin(from, to, -1.0, &within);  // (no path is shorter than 0)
}

ReedsSheppPath ReedsShepp::ShortestUnlessWithin(const Pose2& from, const Pose2& to, double limit_m,
                                                bool* within) const {
  *within = false;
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
  // (A negative or NaN limit never stops the search: every word is solved.)
  *within = ForEachWordUntil(x, y, phi, [&](const UnitWord& w) {
    const double len = UnitLength(w);
    if (len < best_len) {
      best_len = len;
      best = w;
    }
    return len * radius_ <= limit_m;  // (the length as ToPath states it)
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
