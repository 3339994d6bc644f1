// The hybrid A* child kernel (a private header of rteb::hybrid_astar): its AVX2 build (where the
// CPU has AVX2) and its portable build give, bit for bit, the poses, costs and bins that the
// per-child formulas give — also on bin borders, at the heading wrap and outside the dense box —
// and whole searches come out the same with either build.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rteb/core/angle.hpp"
#include "rteb/hybrid_astar/hybrid_astar.hpp"
#include "rteb/voronoi/distance_map.hpp"
#include "search_kernels.hpp"
#include "support/scenario_worlds.hpp"

namespace rteb {
namespace hybrid_astar_detail {
namespace {

struct ForcePortable {
  ForcePortable() { ForcePortableSearchKernels() = true; }
  ~ForcePortable() { ForcePortableSearchKernels() = false; }
};

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The kernel's inputs for one child table, and the reference: each child by the scalar formulas
// the search used before the kernel (WrapAngle, std::floor, the bin index's slot arithmetic).
struct Case {
  std::vector<double> dx, dy, dtheta, base, steering, forward;
  ChildKernelInput in{};

  struct Child {
    double x, y, theta, g, slot;
  };
  Child Reference(std::size_t k) const {
    Child c;
    c.x = in.x + in.cos_theta * dx[k] - in.sin_theta * dy[k];
    c.y = in.y + in.sin_theta * dx[k] + in.cos_theta * dy[k];
    c.theta = WrapAngle(in.theta + dtheta[k]);
    c.g = in.g + base[k] + in.steering_change_weight * std::abs(steering[k] - in.steering);
    c.g += forward[k] > 0.5 ? in.to_forward : in.to_backward;
    const auto ix = static_cast<std::int64_t>(std::floor(c.x * in.inv_bin));
    const auto iy = static_cast<std::int64_t>(std::floor(c.y * in.inv_bin));
    int it = static_cast<int>((c.theta + kPi) * in.inv_heading_bin);
    if (it >= static_cast<int>(in.heading_bins)) it -= static_cast<int>(in.heading_bins);
    const auto rx = ix - static_cast<std::int64_t>(in.box_x0), ry = iy - static_cast<std::int64_t>(in.box_y0);
    const bool dense = rx >= 0 && ry >= 0 && rx < static_cast<std::int64_t>(in.box_nx) &&
                       ry < static_cast<std::int64_t>(in.box_ny);
    c.slot = dense ? static_cast<double>((ry * static_cast<std::int64_t>(in.box_nx) + rx) *
                                             static_cast<std::int64_t>(in.heading_bins) + it)
                   : -1.0;
    return c;
  }

  // Differences between the kernel's outputs and the reference, over every child.
  int Differences() const {
    const std::size_t n = dx.size();
    std::vector<double> x(n), y(n), theta(n), g(n), slot(n);
    ComputeChildren(in, n,
                    {dx.data(), dy.data(), dtheta.data(), base.data(), steering.data(), forward.data(), x.data(),
                     y.data(), theta.data(), g.data(), slot.data()});
    int bad = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const Child r = Reference(k);
      bad += !SameBits(x[k], r.x) + !SameBits(y[k], r.y) + !SameBits(theta[k], r.theta) + !SameBits(g[k], r.g) +
             !SameBits(slot[k], r.slot);
    }
    return bad;
  }
};

// Random parents and children (odd counts, for partial vectors), with parents and children put
// on bin borders and at headings next to +-pi, boxes that some children leave, and zero
// displacements (whose sums keep a -0 heading).
Case RandomCase(std::mt19937_64* rng, std::size_t count) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto pick = [&](double lo, double hi) { return lo + (hi - lo) * unit(*rng); };
  Case c;
  const double bin = std::vector<double>{0.1, 0.3, 0.5, 1.0, 2.0}[(*rng)() % 5];
  c.in.inv_bin = 1.0 / bin;
  c.in.heading_bins = std::vector<double>{4, 72, 73, 360}[(*rng)() % 4];
  c.in.inv_heading_bin = c.in.heading_bins / kTwoPi;
  c.in.box_x0 = std::floor(pick(-50.0, 10.0));
  c.in.box_y0 = std::floor(pick(-50.0, 10.0));
  c.in.box_nx = std::floor(pick(1.0, 60.0));
  c.in.box_ny = std::floor(pick(1.0, 60.0));
  c.in.x = (c.in.box_x0 + pick(-2.0, c.in.box_nx + 2.0)) * bin;
  c.in.y = (c.in.box_y0 + pick(-2.0, c.in.box_ny + 2.0)) * bin;
  if ((*rng)() % 4 == 0) c.in.x = std::round(c.in.x / bin) * bin;  // on a border
  const int heading_kind = static_cast<int>((*rng)() % 5);
  c.in.theta = heading_kind == 0 ? kPi : heading_kind == 1 ? std::nextafter(-kPi, 0.0) : heading_kind == 2 ? -0.0
                                                                                                            : pick(-kPi, kPi);
  if (c.in.theta <= -kPi) c.in.theta = kPi;
  c.in.cos_theta = std::cos(c.in.theta);
  c.in.sin_theta = std::sin(c.in.theta);
  c.in.g = pick(0.0, 100.0);
  c.in.steering = pick(-0.5, 0.5);
  c.in.to_forward = (*rng)() % 2 ? 0.0 : 2.5;
  c.in.to_backward = (*rng)() % 2 ? 0.0 : 2.5;
  c.in.steering_change_weight = 0.01;
  for (std::size_t k = 0; k < count; ++k) {
    const bool zero = (*rng)() % 8 == 0;
    c.dx.push_back(zero ? 0.0 : pick(-4.0, 4.0));
    c.dy.push_back(zero ? 0.0 : pick(-4.0, 4.0));
    c.dtheta.push_back(zero ? ((*rng)() % 2 ? -0.0 : 0.0) : pick(-3.1, 3.1));
    c.base.push_back(pick(0.5, 4.0));
    c.steering.push_back(pick(-0.5, 0.5));
    c.forward.push_back((*rng)() % 2 ? 1.0 : 0.0);
  }
  return c;
}

TEST(ChildKernel, MatchesThePerChildFormulasInBothBuilds) {
  std::mt19937_64 rng(5);
  for (int round = 0; round < 3000; ++round) {
    const Case c = RandomCase(&rng, 1 + static_cast<std::size_t>(round % 61));
    EXPECT_EQ(c.Differences(), 0) << "round " << round;
    ForcePortable force;
    EXPECT_EQ(c.Differences(), 0) << "round " << round << " (portable)";
  }
}

TEST(ChildKernel, HeadingsNextToTheWrapAndBinsNextToTheirBorders) {
  // A parent at +pi turning left and at the smallest heading above -pi turning right: the sums
  // leave (-pi, pi] by a hair; children that land a rounding error either side of a bin border.
  std::mt19937_64 rng(9);
  Case c = RandomCase(&rng, 0);
  c.in.inv_bin = 2.0;
  c.in.box_x0 = c.in.box_y0 = -10.0;
  c.in.box_nx = c.in.box_ny = 20.0;
  for (double theta : {kPi, std::nextafter(-kPi, 0.0)}) {
    c.in.theta = theta;
    c.in.cos_theta = std::cos(theta);
    c.in.sin_theta = std::sin(theta);
    c.in.x = 0.5;
    c.in.y = -0.5;
    c.dx.clear(), c.dy.clear(), c.dtheta.clear(), c.base.clear(), c.steering.clear(), c.forward.clear();
    for (double d : {1e-17, -1e-17, 0.0, 1e-9, -1e-9, 0.5, std::nextafter(0.5, 1.0), std::nextafter(0.5, 0.0)}) {
      c.dx.push_back(d);
      c.dy.push_back(-d);
      c.dtheta.push_back(d);
      c.base.push_back(1.0);
      c.steering.push_back(0.0);
      c.forward.push_back(1.0);
    }
    EXPECT_EQ(c.Differences(), 0);
    ForcePortable force;
    EXPECT_EQ(c.Differences(), 0);
  }
}

TEST(ChildKernel, WholeSearchesAgreeInBothBuilds) {
  for (const char* name : {"wall_gap", "narrow_gap", "parallel_park", "u_turn"}) {
    const testing::Scenario s = testing::ScenarioByName(name);
    DistanceMap map;
    ASSERT_TRUE(map.Build(s.grid).ok());
    const CircleFootprintChecker checker(map, s.vehicle.footprint, CircleFootprintChecker::Options());
    HybridAStar planner(s.vehicle.model, HybridAStar::Options());
    const HybridAStarResult a = planner.Plan(s.start, s.goal, checker);
    HybridAStarResult b;
    {
      ForcePortable force;
      b = planner.Plan(s.start, s.goal, checker);
    }
    ASSERT_EQ(a.status, HybridAStarStatus::kFound) << name;
    ASSERT_EQ(b.path.size(), a.path.size()) << name;
    for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(b.path.poses[i].pose, a.path.poses[i].pose) << name;
    EXPECT_EQ(b.statistics.expansions, a.statistics.expansions) << name;
    EXPECT_EQ(b.statistics.nodes_generated, a.statistics.nodes_generated) << name;
  }
}

}  // namespace
}  // namespace hybrid_astar_detail
}  // namespace rteb
