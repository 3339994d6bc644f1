#include "rteb/hybrid_astar/reeds_shepp.hpp"

#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "rteb/core/angle.hpp"
#include "rteb/hybrid_astar/arc.hpp"

namespace rteb {
namespace {

Pose2 RandomPose(std::mt19937& rng, double extent) {
  std::uniform_real_distribution<double> pos(-extent, extent), ang(-kPi, kPi);
  return Pose2(pos(rng), pos(rng), ang(rng));
}

double PoseError(const Pose2& a, const Pose2& b) {
  return std::max(Distance(a, b), std::abs(AngleDiff(a.theta(), b.theta())));
}

// ---- An independent brute force: every one of the 48 words of Reeds & Shepp's table, as
// letters, driving directions and which of three unknown magnitudes (t, u, v) each segment
// takes (or a fixed pi/2), solved numerically by Newton's method from many starts. ----
struct SegSpec {
  char letter;  // 'L', 'S', 'R'
  int gear;     // +1 forward, -1 backward
  int param;    // 0, 1, 2 = t, u, v; -1 = fixed pi/2
};
using WordSpec = std::vector<SegSpec>;

std::vector<WordSpec> AllFortyEightWords() {
  std::vector<WordSpec> words;
  const char lr[2] = {'L', 'R'};
  auto other = [](char c) { return c == 'L' ? 'R' : 'L'; };
  for (int g : {1, -1}) {
    for (char a : lr) {
      // CSC: 8 words.
      for (char c : lr) words.push_back({{a, g, 0}, {'S', g, 1}, {c, g, 2}});
      const char b = other(a);
      // C|C|C, C|CC, CC|C: 12 words.
      words.push_back({{a, g, 0}, {b, -g, 1}, {a, g, 2}});
      words.push_back({{a, g, 0}, {b, -g, 1}, {a, -g, 2}});
      words.push_back({{a, g, 0}, {b, g, 1}, {a, -g, 2}});
      // CCu|CuC and C|CuCu|C: 8 words.
      words.push_back({{a, g, 0}, {b, g, 1}, {a, -g, 1}, {b, -g, 2}});
      words.push_back({{a, g, 0}, {b, -g, 1}, {a, -g, 1}, {b, g, 2}});
      // C|C(pi/2)SC and CSC(pi/2)|C: 16 words.
      for (char c : lr) {
        words.push_back({{a, g, 0}, {b, -g, -1}, {'S', -g, 1}, {c, -g, 2}});
        words.push_back({{c, g, 0}, {'S', g, 1}, {b, g, -1}, {a, -g, 2}});
      }
      // C|C(pi/2)SC(pi/2)|C: 4 words.
      words.push_back({{a, g, 0}, {b, -g, -1}, {'S', -g, 1}, {a, -g, -1}, {b, g, 2}});
    }
  }
  return words;
}

Pose2 DriveWord(const WordSpec& w, const double p[3]) {
  Pose2 pose;
  for (const SegSpec& s : w) {
    const double mag = s.param < 0 ? kPi / 2.0 : p[s.param];
    const double kappa = s.letter == 'L' ? 1.0 : (s.letter == 'R' ? -1.0 : 0.0);
    pose = PropagateArc(pose, kappa, s.gear * mag);
  }
  return pose;
}

double WordLength(const WordSpec& w, const double p[3]) {
  double len = 0.0;
  for (const SegSpec& s : w) len += s.param < 0 ? kPi / 2.0 : std::abs(p[s.param]);
  return len;
}

// Shortest length of any solution of the word found from `starts` Newton starts; +inf if none.
double SolveWordNumerically(const WordSpec& w, const Pose2& goal, std::mt19937& rng, int starts) {
  std::uniform_real_distribution<double> arc(0.0, kPi), straight(0.0, 8.0);
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s < starts; ++s) {
    double p[3] = {arc(rng), straight(rng), arc(rng)};
    for (int iter = 0; iter < 40; ++iter) {
      auto residual = [&](const double q[3], double r[3]) {
        const Pose2 e = DriveWord(w, q);
        r[0] = e.x() - goal.x();
        r[1] = e.y() - goal.y();
        r[2] = AngleDiff(e.theta(), goal.theta());
      };
      double r[3];
      residual(p, r);
      if (std::abs(r[0]) + std::abs(r[1]) + std::abs(r[2]) < 1e-11) break;
      double jac[3][3];
      for (int j = 0; j < 3; ++j) {
        double q[3] = {p[0], p[1], p[2]};
        q[j] += 1e-7;
        double rq[3];
        residual(q, rq);
        for (int i = 0; i < 3; ++i) jac[i][j] = (rq[i] - r[i]) / 1e-7;
      }
      const Eigen::Matrix3d J = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(&jac[0][0]);
      const Eigen::Vector3d step = J.completeOrthogonalDecomposition().solve(Eigen::Vector3d(r[0], r[1], r[2]));
      const double scale = std::min(1.0, 1.0 / std::max(1e-12, step.cwiseAbs().maxCoeff()));
      for (int j = 0; j < 3; ++j) p[j] -= scale * step[j];
    }
    const bool nonneg = p[0] >= -1e-9 && p[1] >= -1e-9 && p[2] >= -1e-9;
    if (nonneg && PoseError(DriveWord(w, p), goal) < 1e-8) best = std::min(best, WordLength(w, p));
  }
  return best;
}

TEST(ReedsShepp, RejectsBadRadius) {
  EXPECT_THROW(ReedsShepp(0.0), std::invalid_argument);
  EXPECT_THROW(ReedsShepp(-1.0), std::invalid_argument);
  EXPECT_THROW(ReedsShepp(std::nan("")), std::invalid_argument);
}

TEST(ReedsShepp, KnownLengths) {
  const ReedsShepp rs(2.0);
  EXPECT_NEAR(rs.Distance(Pose2(), Pose2(5, 0, 0)), 5.0, 1e-9);
  EXPECT_NEAR(rs.Distance(Pose2(), Pose2(-5, 0, 0)), 5.0, 1e-9);
  // A quarter of the turning circle to the left: (rho, rho, pi/2), length pi rho / 2.
  EXPECT_NEAR(rs.Distance(Pose2(), Pose2(2, 2, kPi / 2)), kPi, 1e-9);
  EXPECT_EQ(rs.Shortest(Pose2(), Pose2(5, 0, 0)).Word(), "S+");
  EXPECT_EQ(rs.Shortest(Pose2(), Pose2(-5, 0, 0)).Word(), "S-");
  EXPECT_EQ(rs.Shortest(Pose2(), Pose2(2, -2, -kPi / 2)).Word(), "R+");
  EXPECT_NEAR(rs.Distance(Pose2(1, 2, 0.3), Pose2(1, 2, 0.3)), 0.0, 1e-9);
}

TEST(ReedsShepp, NonFinitePosesGiveNoPath) {
  const ReedsShepp rs(1.0);
  EXPECT_FALSE(rs.Shortest(Pose2(std::nan(""), 0, 0), Pose2()).valid());
  EXPECT_TRUE(std::isinf(rs.Distance(Pose2(), Pose2(0, INFINITY, 0))));
  EXPECT_TRUE(rs.AllPaths(Pose2(), Pose2(0, 0, std::nan(""))).empty());
}

TEST(ReedsShepp, EveryWordEndsAtTheTarget) {
  std::mt19937 rng(42);
  for (double radius : {0.5, 1.0, 1.7, 7.46}) {
    const ReedsShepp rs(radius);
    for (int i = 0; i < 500; ++i) {
      const Pose2 a = RandomPose(rng, 4.0 * radius), b = RandomPose(rng, 4.0 * radius);
      const auto paths = rs.AllPaths(a, b);
      ASSERT_FALSE(paths.empty());
      for (const auto& p : paths) {
        EXPECT_LT(PoseError(ReedsShepp::EndPose(a, p), b), 1e-6) << p.Word() << " from " << a << " to " << b;
      }
      const auto best = rs.Shortest(a, b);
      EXPECT_LT(PoseError(ReedsShepp::EndPose(a, best), b), 1e-6);
      for (const auto& p : paths) EXPECT_LE(best.length_m, p.length_m + 1e-12);
    }
  }
}

TEST(ReedsShepp, CoversAllFortyEightWords) {
  // Over many random pose pairs, the formulas and their symmetries produce every word of the
  // 48-word table (zero-length segments aside).
  std::set<std::string> table;
  for (const WordSpec& w : AllFortyEightWords()) {
    std::string s;
    for (const SegSpec& seg : w) {
      s += seg.letter;
      s += seg.gear > 0 ? '+' : '-';
    }
    table.insert(s);
  }
  ASSERT_EQ(table.size(), 48u);
  std::set<std::string> seen;
  std::mt19937 rng(7);
  const ReedsShepp rs(1.0);
  for (int i = 0; i < 20000; ++i) {
    for (const auto& p : rs.AllPaths(Pose2(), RandomPose(rng, 4.0))) {
      bool nonzero = true;
      for (int k = 0; k < p.num_segments; ++k) nonzero = nonzero && std::abs(p.segments[static_cast<std::size_t>(k)].length_m) >= 1e-9;
      if (nonzero) seen.insert(p.Word());
    }
  }
  for (const std::string& w : table) EXPECT_TRUE(seen.count(w)) << "word never produced: " << w;
  for (const std::string& w : seen) EXPECT_TRUE(table.count(w)) << "not a Reeds-Shepp word: " << w;
}

TEST(ReedsShepp, ShortestIsMinimumOverBruteForceWords) {
  std::mt19937 rng(2024);
  const ReedsShepp rs(1.0);
  const auto words = AllFortyEightWords();
  int agree = 0;
  const int cases = 30;
  for (int i = 0; i < cases; ++i) {
    const Pose2 goal = RandomPose(rng, 3.0);
    double brute = std::numeric_limits<double>::infinity();
    for (const WordSpec& w : words) brute = std::min(brute, SolveWordNumerically(w, goal, rng, 5));
    const double shortest = rs.Distance(Pose2(), goal);
    ASSERT_TRUE(std::isfinite(brute));
    // No path the brute force finds is shorter than ours.
    EXPECT_LE(shortest, brute + 1e-6) << "goal " << goal;
    if (std::abs(shortest - brute) < 1e-6) ++agree;
  }
  // The brute force is a local search, so it may miss the best solution of a word now and then;
  // it finds our optimum in the large majority of cases.
  EXPECT_GE(agree, cases * 8 / 10);
  RecordProperty("brute_force_agreement", agree);
}

TEST(ReedsShepp, LengthsHaveTheKnownSymmetries) {
  std::mt19937 rng(11);
  const ReedsShepp rs(1.3);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a = RandomPose(rng, 5.0), b = RandomPose(rng, 5.0);
    const double d = rs.Distance(a, b);
    // Reversal: the path from b to a is the same path driven backwards.
    EXPECT_NEAR(rs.Distance(b, a), d, 1e-9);
    // Invariance under rigid motions of the plane.
    const Pose2 t(1.5, -2.0, 0.7);
    EXPECT_NEAR(rs.Distance(t * a, t * b), d, 1e-9);
    // Reflection about the x axis.
    EXPECT_NEAR(rs.Distance(Pose2(a.x(), -a.y(), -a.theta()), Pose2(b.x(), -b.y(), -b.theta())), d, 1e-9);
    // Time flip in the start frame: (x, y, phi) and (-x, y, -phi) are equally far.
    const Pose2 rel = a.Inverse() * b;
    EXPECT_NEAR(rs.Distance(Pose2(), Pose2(-rel.x(), rel.y(), -rel.theta())), d, 1e-9);
    // A lower bound: never shorter than the straight line.
    EXPECT_GE(d, Distance(a, b) - 1e-9);
  }
}

// ShortestUnlessWithin: Shortest() exactly when the limit is below the distance; otherwise a
// path no longer than the limit (not always the shortest) that ends at the target.
TEST(ReedsShepp, ShortestUnlessWithinStopsAtTheFirstPathWithinTheLimit) {
  std::mt19937 rng(17);
  const ReedsShepp rs(2.5);
  int not_shortest = 0;
  for (int i = 0; i < 2000; ++i) {
    const Pose2 a = RandomPose(rng, 12.0), b = RandomPose(rng, 12.0);
    const ReedsSheppPath shortest = rs.Shortest(a, b);
    bool within = true;
    for (const double below : {-1.0, 0.0, shortest.length_m * (1.0 - 1e-9) - 1e-9}) {
      const ReedsSheppPath p = rs.ShortestUnlessWithin(a, b, below, &within);
      EXPECT_FALSE(within);
      ASSERT_EQ(p.num_segments, shortest.num_segments);
      EXPECT_EQ(p.length_m, shortest.length_m);
      EXPECT_EQ(p.Word(), shortest.Word());
    }
    std::uniform_real_distribution<double> extra(0.0, 20.0);
    const double limit = shortest.length_m + extra(rng);
    const ReedsSheppPath p = rs.ShortestUnlessWithin(a, b, limit, &within);
    EXPECT_TRUE(within);
    EXPECT_LE(p.length_m, limit);
    EXPECT_GE(p.length_m, shortest.length_m);
    EXPECT_LT(PoseError(ReedsShepp::EndPose(a, p), b), 1e-6);
    if (p.length_m > shortest.length_m + 1e-9) ++not_shortest;
  }
  EXPECT_GT(not_shortest, 0) << "every early stop found the shortest path: the limit is not used";
  bool within = true;
  const ReedsSheppPath nan_limit = rs.ShortestUnlessWithin(Pose2(), Pose2(3.0, 1.0, 0.5), std::nan(""), &within);
  EXPECT_FALSE(within);
  EXPECT_EQ(nan_limit.length_m, rs.Shortest(Pose2(), Pose2(3.0, 1.0, 0.5)).length_m);
  const ReedsSheppPath bad = rs.ShortestUnlessWithin(Pose2(std::nan(""), 0.0, 0.0), Pose2(), 100.0, &within);
  EXPECT_FALSE(within);
  EXPECT_FALSE(bad.valid());
}

TEST(ReedsShepp, TriangleInequality) {
  std::mt19937 rng(5);
  const ReedsShepp rs(1.0);
  for (int i = 0; i < 2000; ++i) {
    const Pose2 a = RandomPose(rng, 3.0), b = RandomPose(rng, 3.0), c = RandomPose(rng, 3.0);
    EXPECT_LE(rs.Distance(a, c), rs.Distance(a, b) + rs.Distance(b, c) + 1e-9);
  }
}

TEST(ReedsShepp, SampleIsDenseAndEndsAtTheEndPose) {
  std::mt19937 rng(3);
  const ReedsShepp rs(1.7);
  for (int i = 0; i < 200; ++i) {
    const Pose2 a = RandomPose(rng, 6.0), b = RandomPose(rng, 6.0);
    const auto path = rs.Shortest(a, b);
    std::vector<PathPose> poses;
    ReedsShepp::Sample(a, path, 0.1, true, &poses);
    ASSERT_GE(poses.size(), 2u);
    EXPECT_EQ(poses.front().pose, a);
    EXPECT_LT(PoseError(poses.back().pose, b), 1e-6);
    int changes = 0;
    for (std::size_t k = 1; k < poses.size(); ++k) {
      EXPECT_LE(Distance(poses[k - 1].pose, poses[k].pose), 0.1 + 1e-9);
      if (k + 1 < poses.size() && poses[k].direction != poses[k - 1].direction) ++changes;
    }
    EXPECT_EQ(changes, path.DirectionChanges());
    // Each pose moves towards the next one in its direction of travel.
    for (std::size_t k = 0; k + 1 < poses.size(); ++k) {
      const Eigen::Vector2d step = poses[k + 1].pose.position() - poses[k].pose.position();
      if (step.norm() < 1e-9) continue;
      const double along = step.dot(poses[k].pose.heading()) * static_cast<int>(poses[k].direction);
      EXPECT_GT(along, 0.0);
    }
  }
}

TEST(ReedsShepp, PoseAtInterpolatesAlongThePath) {
  const ReedsShepp rs(1.0);
  const Pose2 a(0, 0, 0), b(-3, 1, 2.0);
  const auto path = rs.Shortest(a, b);
  EXPECT_EQ(ReedsShepp::PoseAt(a, path, 0.0), a);
  EXPECT_LT(PoseError(ReedsShepp::PoseAt(a, path, path.length_m), b), 1e-9);
  EXPECT_LT(PoseError(ReedsShepp::PoseAt(a, path, path.length_m + 5.0), b), 1e-9);
}

}  // namespace
}  // namespace rteb
