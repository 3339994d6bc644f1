#include "rteb/hybrid_astar/hybrid_astar.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "obstacle_heuristic.hpp"
#include "rteb/core/angle.hpp"
#include "rteb/hybrid_astar/arc.hpp"
#include "rteb/hybrid_astar/reeds_shepp.hpp"
#include "search_kernels.hpp"
#include "search_buffers.hpp"

namespace rteb {

using hybrid_astar_detail::BinIndex;
using hybrid_astar_detail::BinRecord;
using hybrid_astar_detail::Node;
using hybrid_astar_detail::ObstacleHeuristic;
using hybrid_astar_detail::OpenList;

const char* ToString(HybridAStarHeuristic heuristic) {
  switch (heuristic) {
    case HybridAStarHeuristic::kPaper: return "paper";
    case HybridAStarHeuristic::kAdmissible: return "admissible";
    case HybridAStarHeuristic::kObstacleAware: return "obstacle_aware";
  }
  return "invalid";
}

const char* ToString(HybridAStarStatus status) {
  switch (status) {
    case HybridAStarStatus::kFound: return "found";
    case HybridAStarStatus::kStartInCollision: return "start in collision";
    case HybridAStarStatus::kGoalInCollision: return "goal in collision";
    case HybridAStarStatus::kStartOutsideMap: return "start outside the map";
    case HybridAStarStatus::kGoalOutsideMap: return "goal outside the map";
    case HybridAStarStatus::kNoPath: return "no path";
    case HybridAStarStatus::kBudgetExhausted: return "budget exhausted";
    case HybridAStarStatus::kCancelled: return "cancelled";
    case HybridAStarStatus::kInvalidInput: return "invalid input";
  }
  return "invalid";
}

std::string HybridAStarResult::BriefReport() const {
  std::ostringstream os;
  os << "hybrid A*: " << ToString(status) << " (" << message << "); expansions " << statistics.expansions
     << ", nodes " << statistics.nodes_generated << ", time " << statistics.planning_time_s * 1e3 << " ms";
  if (IsSolutionUsable()) {
    os << ", length " << statistics.path_length_m << " m, direction changes " << statistics.direction_changes
       << (statistics.goal_by_analytic_shot ? ", ends with a Reeds-Shepp shot" : "");
  }
  return os.str();
}

bool HybridAStar::Options::IsValid(std::string* why) const {
  auto fail = [why](const std::string& msg) {
    if (why) *why = "HybridAStar::Options: " + msg;
    return false;
  };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto nonnegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!(positive(steering_resolution) && steering_resolution <= 1.0))
    return fail("steering_resolution (r_s) must be in (0, 1]");
  if (!(positive(arc_resolution) && arc_resolution <= 1.0)) return fail("arc_resolution (r_a) must be in (0, 1]");
  if (!positive(max_arc_length_m)) return fail("max_arc_length_m (s_max) must be finite and > 0");
  if (!positive(forward_weight)) return fail("forward_weight (lambda_f) must be finite and > 0");
  if (!positive(backward_weight)) return fail("backward_weight (lambda_b) must be finite and > 0");
  if (!nonnegative(steering_weight)) return fail("steering_weight (lambda_s) must be finite and >= 0");
  if (!nonnegative(steering_change_weight)) return fail("steering_change_weight (lambda_sc) must be finite and >= 0");
  if (!nonnegative(gear_switch_penalty)) return fail("gear_switch_penalty must be finite and >= 0");
  if (heuristic != HybridAStarHeuristic::kPaper && heuristic != HybridAStarHeuristic::kAdmissible &&
      heuristic != HybridAStarHeuristic::kObstacleAware)
    return fail("heuristic must be kPaper, kAdmissible or kObstacleAware");
  if (!positive(heuristic_weight)) return fail("heuristic_weight (lambda_heu) must be finite and > 0");
  if (!(std::isfinite(tie_breaking) && tie_breaking >= 1.0)) return fail("tie_breaking (eta) must be finite and >= 1");
  if (!positive(heuristic_cell_m)) return fail("heuristic_cell_m must be finite and > 0");
  if (!nonnegative(xy_bin_m)) return fail("xy_bin_m must be finite and >= 0 (0: scaled with the vehicle)");
  if (heading_bins < 4 || heading_bins > 3600) return fail("heading_bins must be in [4, 3600]");
  if (!positive(collision_step_m)) return fail("collision_step_m must be finite and > 0");
  if (!positive(goal_position_tolerance_m)) return fail("goal_position_tolerance_m must be finite and > 0");
  if (!positive(goal_heading_tolerance_rad)) return fail("goal_heading_tolerance_rad must be finite and > 0");
  if (analytic_shot_interval < 0) return fail("analytic_shot_interval must be >= 0");
  if (max_expansions <= 0) return fail("max_expansions must be > 0");
  if (!positive(max_planning_time_s)) return fail("max_planning_time_s must be finite and > 0");
  if (!positive(path_spacing_m)) return fail("path_spacing_m must be finite and > 0");
  return true;
}

namespace {

// A pose along a ray, relative to the ray's start: position and heading's cosine and sine.
struct RaySample {
  double s = 0.0;  // arc length from the start (magnitude), metres
  double dx = 0.0, dy = 0.0, c = 1.0, sn = 0.0;
};

// All primitives with one steering and one direction share their path: they are prefixes of
// the longest one, which is collision-checked once per expansion.
struct Ray {
  double steering = 0.0;
  double curvature = 0.0;
  int direction = 1;
  double sweep = 1.0;
  // 1 / sweep rounded down by an ulp, so that d * inv_sweep never exceeds d / sweep: the skips
  // multiply instead of dividing (a division sat on the trace's chain from one check to the next).
  double inv_sweep = 1.0;
  std::vector<int> primitives;   // ascending length
  std::vector<int> end_sample;   // per primitive, the sample at its end
  std::vector<RaySample> samples;
  std::vector<double> sample_s;  // samples[i].s, contiguous for the skips' searches
  // The ray's children in the expansion's child table (HybridAStar::Impl::ChildTable): the
  // j-th primitive's child is first_child + j.
  int first_child = 0;
};

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// `length_m` rounded to a whole number (>= 1) of map cells of `resolution_m`.
double SnapToResolution(double length_m, double resolution_m) {
  return std::max(1.0, std::round(length_m / resolution_m)) * resolution_m;
}

}  // namespace

struct HybridAStar::Impl {
  AckermannModel model;
  Options options;
  std::vector<MotionPrimitive> primitives;
  std::vector<double> primitive_base_cost;
  std::vector<Ray> rays;
  double rays_step = -1.0;
  ReedsShepp rs;

  // Buffers kept between calls.
  std::vector<Node> nodes;
  OpenList open;
  BinIndex bins;
  ObstacleHeuristic obstacle;
  std::vector<int> chain;
  std::vector<double> end_clearance;  // TraceRay's output, one per primitive of the ray
  // Every primitive's child constants, ray after ray (Ray::first_child is a ray's first), side
  // by side so that an expansion's first pass runs over all of its children in one loop.
  struct ChildTable {
    std::vector<double> dx, dy, dtheta, base_cost, steering;
    std::vector<double> forward;  // 1 for a forward child, 0 for a backward one
    double max_abs_dtheta = 0.0;
  } table;
  // The current expansion's children, indexed as the table: pose, cost and the bin's dense slot
  // in the index (-1 when the bin is hashed).
  struct Children {
    std::vector<double> x, y, theta, g, slot;
    void Resize(std::size_t n) {
      x.resize(n);
      y.resize(n);
      theta.resize(n);
      g.resize(n);
      slot.resize(n);
    }
  } children;

  // Per-search state (kept so that a search whose budget ran out can be resumed).
  const CollisionChecker* checker = nullptr;
  std::uint64_t checker_revision = 0;  // the checker's Revision() when the search last measured
  Pose2 start;
  Pose2 goal;
  bool resumable = false;
  // Map epochs: 0 for a Plan, one more at every Resume whose checker may answer differently
  // (a changed revision). A way to the goal is returned only once every motion on it is known
  // free in the current epoch (FirstStaleOnChain).
  std::uint32_t epoch = 0;
  std::vector<std::int8_t> subtree_state;  // StaleSubtree's scratch
  // Per primitive, its ray and its place in the ray (Ray::primitives).
  std::vector<int> primitive_ray, primitive_rank;
  bool start_shot_tried = false;  // a failed shot from the start, tried before the 2-D field
  // Lower bounds on the shots' lengths (obstacle_heuristic.hpp), built within a search once
  // kShotsBeforeBound shots have failed; forgotten by every Plan and Resume (the map may change).
  hybrid_astar_detail::ShotBound shot_bound;
  bool shot_bound_built = false;
  static constexpr int kShotsBeforeBound = 16;
  HybridAStarStatistics totals;  // of the search so far, over Plan and every Resume
  double bin_m = 0.5;
  // Bins a metre and a radian: BinOf multiplies (a division per coordinate and child was a few
  // per cent of the search).
  double inv_bin = 2.0, inv_heading_bin = 1.0;
  double heuristic_scale = 1.0;  // lambda_heu * eta
  long long checks = 0;

  Impl(const AckermannModel& m, const Options& o)
      : model(m), options(o), rs(m.MinTurningRadius()), heuristic_scale(o.heuristic_weight * o.tie_breaking) {
    primitives = BuildMotionPrimitives(model, options.steering_resolution, options.arc_resolution,
                                       options.max_arc_length_m, options.allow_reverse);
    for (const MotionPrimitive& p : primitives) {
      const double len = std::abs(p.arc_length_m);
      const double w = p.arc_length_m > 0.0 ? options.forward_weight : options.backward_weight;
      primitive_base_cost.push_back(w * len + options.steering_weight * std::abs(p.steering_rad) * len);
    }
    // Group the primitives into rays.
    for (int i = 0; i < static_cast<int>(primitives.size()); ++i) {
      const MotionPrimitive& p = primitives[static_cast<std::size_t>(i)];
      const int dir = p.arc_length_m > 0.0 ? 1 : -1;
      Ray* ray = nullptr;
      for (Ray& r : rays)
        if (r.direction == dir && r.steering == p.steering_rad) ray = &r;
      if (!ray) {
        rays.emplace_back();
        ray = &rays.back();
        ray->steering = p.steering_rad;
        ray->curvature = p.curvature_per_m;
        ray->direction = dir;
      }
      ray->primitives.push_back(i);
    }
    primitive_ray.assign(primitives.size(), -1);
    primitive_rank.assign(primitives.size(), -1);
    for (std::size_t k = 0; k < rays.size(); ++k) {
      Ray& r = rays[k];
      std::sort(r.primitives.begin(), r.primitives.end(), [this](int a, int b) {
        return std::abs(primitives[static_cast<std::size_t>(a)].arc_length_m) <
               std::abs(primitives[static_cast<std::size_t>(b)].arc_length_m);
      });
      for (std::size_t j = 0; j < r.primitives.size(); ++j) {
        primitive_ray[static_cast<std::size_t>(r.primitives[j])] = static_cast<int>(k);
        primitive_rank[static_cast<std::size_t>(r.primitives[j])] = static_cast<int>(j);
      }
    }
  }

  // Samples every ray so that no body point moves more than `step` between samples.
  void PrepareRays(double step) {
    bool same = step == rays_step;
    for (const Ray& r : rays) same = same && checker->SweepFactor(r.curvature) == r.sweep;
    if (same) return;
    rays_step = step;
    for (Ray& r : rays) {
      r.sweep = checker->SweepFactor(r.curvature);
      r.inv_sweep = std::nextafter(1.0 / r.sweep, 0.0);
      const double longest = std::abs(primitives[static_cast<std::size_t>(r.primitives.back())].arc_length_m);
      const int n = std::max(1, static_cast<int>(std::ceil(longest * r.sweep / step - 1e-9)));
      std::vector<double> s;
      for (int k = 1; k <= n; ++k) s.push_back(longest * k / n);
      for (int p : r.primitives) s.push_back(std::abs(primitives[static_cast<std::size_t>(p)].arc_length_m));
      std::sort(s.begin(), s.end());
      r.samples.clear();
      for (double v : s) {
        if (!r.samples.empty() && v - r.samples.back().s < 1e-9) continue;
        const Pose2 q = PropagateArc(Pose2(), r.curvature, r.direction * v);
        r.samples.push_back({v, q.x(), q.y(), std::cos(q.theta()), std::sin(q.theta())});
      }
      r.sample_s.clear();
      for (const RaySample& q : r.samples) r.sample_s.push_back(q.s);
      r.end_sample.clear();
      for (int p : r.primitives) {
        const double len = std::abs(primitives[static_cast<std::size_t>(p)].arc_length_m);
        int idx = 0;
        while (idx + 1 < static_cast<int>(r.samples.size()) && r.samples[static_cast<std::size_t>(idx)].s < len - 1e-9) ++idx;
        r.end_sample.push_back(idx);
      }
      end_clearance.resize(std::max(end_clearance.size(), r.end_sample.size()));
    }
    // The child table: per primitive, its end pose relative to the start (the ray's sample at
    // its end), heading change, cost before the steering-change term, steering and direction.
    table = ChildTable();
    for (Ray& r : rays) {
      r.first_child = static_cast<int>(table.dx.size());
      for (std::size_t j = 0; j < r.primitives.size(); ++j) {
        const auto pi = static_cast<std::size_t>(r.primitives[j]);
        const MotionPrimitive& p = primitives[pi];
        const RaySample& q = r.samples[static_cast<std::size_t>(r.end_sample[j])];
        const double dtheta = p.curvature_per_m * p.arc_length_m;
        table.dx.push_back(q.dx);
        table.dy.push_back(q.dy);
        table.dtheta.push_back(dtheta);
        table.base_cost.push_back(primitive_base_cost[pi]);
        table.steering.push_back(p.steering_rad);
        table.forward.push_back(r.direction > 0 ? 1.0 : 0.0);
        table.max_abs_dtheta = std::max(table.max_abs_dtheta, std::abs(dtheta));
      }
    }
    children.Resize(table.dx.size());
  }

  // Number of consecutive collision-free samples of `ray` from the node's pose among its first
  // `limit` samples (the prefix that the children still needed end on), using the clearance to
  // skip samples that cannot collide.
  // `certified_m` is a free distance already known for the start pose: samples whose body
  // points move less than that need no check. end_clearance[j] receives a certified free
  // distance (>= 0) at the end of the ray's j-th primitive, for the primitives that end on a
  // free sample within the limit (only those ends are ever read).
  int TraceRay(const Ray& ray, double x, double y, double c, double s, double certified_m, int limit) {
    const int n = std::min(limit, static_cast<int>(ray.samples.size()));
    const int ends = static_cast<int>(ray.end_sample.size());
    int i = 0, e = 0;
    double base_s = 0.0, base_d = certified_m;
    auto certify = [&](int upto) {  // the clearance bound of the primitive ends in [i, upto)
      for (; e < ends && ray.end_sample[static_cast<std::size_t>(e)] < upto; ++e) {
        const double end_s = ray.samples[static_cast<std::size_t>(ray.end_sample[static_cast<std::size_t>(e)])].s;
        end_clearance[static_cast<std::size_t>(e)] = std::max(0.0, base_d - (end_s - base_s) * ray.sweep);
      }
    };
    auto skip = [&](int j, double reach) {  // the first sample from j that lies beyond `reach`
      // The usual case first (written so that a NaN reach would move on by one sample only).
      if (j >= n || !(ray.sample_s[static_cast<std::size_t>(j)] <= reach)) return j;
      // std::upper_bound over samples j + 1 ..., as a bisection whose steps are selects, not
      // branches (where it stops is unpredictable): `base` is always a sample <= reach.
      const double* base = ray.sample_s.data() + j;
      std::size_t len = ray.sample_s.size() - static_cast<std::size_t>(j);
      while (len > 1) {
        const std::size_t half = len / 2;
        base = base[half] <= reach ? base + half : base;
        len -= half;
      }
      return static_cast<int>(base - ray.sample_s.data()) + 1;
    };
    {
      const int j = skip(0, certified_m * ray.inv_sweep);
      certify(j);
      i = j;
    }
    while (i < n) {
      const RaySample& q = ray.samples[static_cast<std::size_t>(i)];
      const double d = checker->FreeDistance(x + c * q.dx - s * q.dy, y + s * q.dx + c * q.dy, c * q.c - s * q.sn,
                                             s * q.c + c * q.sn);
      ++checks;
      if (!(d >= 0.0)) return i;  // may collide (a NaN answer too)
      base_s = q.s;
      base_d = d;
      const int j = skip(i + 1, q.s + d * ray.inv_sweep);
      certify(j);
      i = j;
    }
    return n;
  }

  // True when the arc from `pose` is collision-free, sampled at `step` with clearance skipping.
  bool TraceArc(const Pose2& pose, double curvature, double length, double step) {
    const double mag = std::abs(length);
    if (mag < 1e-12) return true;
    const double sweep = checker->SweepFactor(curvature);
    const int n = std::max(1, static_cast<int>(std::ceil(mag * sweep / step - 1e-9)));
    int k = 1;
    while (k <= n) {
      const double s = mag * k / n;
      const Pose2 q = PropagateArc(pose, curvature, length >= 0.0 ? s : -s);
      const double d = checker->FreeDistance(q);
      ++checks;
      if (!(d >= 0.0)) return false;  // may collide (a NaN answer too)
      const double reach = s + d / sweep;
      // The next sample beyond `reach`: the first k' > k with mag k' / n > reach (or n + 1), by
      // bisection (mag k / n does not decrease with k, also in floating point).
      // (Written so that a NaN reach would move on by one sample only.)
      int lo = k + 1, hi = n + 1;
      if (lo <= n && mag * lo / n <= reach) {
        while (lo < hi) {
          const int mid = lo + (hi - lo) / 2;
          if (mag * mid / n > reach) hi = mid;
          else lo = mid + 1;
        }
      }
      k = lo;
    }
    return true;
  }

  // The (x, y, theta) bin of a pose, as integer coordinates; theta in [-pi, pi].
  struct Bin {
    std::int64_t ix, iy;
    int it;
  };
  Bin BinOf(double x, double y, double theta) const {
    // (theta + pi) * inv_heading_bin is in [0, heading_bins] here, where truncation is floor.
    int it = static_cast<int>((theta + kPi) * inv_heading_bin);
    if (it >= options.heading_bins) it -= options.heading_bins;
    assert(it >= 0 && it < options.heading_bins && "BinOf: theta outside [-pi, pi]");
    return {FloorToInt(x * inv_bin), FloorToInt(y * inv_bin), it};
  }
  // std::floor as an integer for |v| < 2^62, without the library call (this build's baseline ISA
  // has no rounding instruction).
  static std::int64_t FloorToInt(double v) {
    const auto i = static_cast<std::int64_t>(v);
    return static_cast<double>(i) > v ? i - 1 : i;
  }
  // An expansion's first pass: every child's pose, cost g and bin, from the node and the cosine
  // c and sine sn of its heading (search_kernels.hpp).
  void ComputeChildren(const Node& node, double c, double sn) {
    hybrid_astar_detail::ChildKernelInput in;
    in.x = node.x;
    in.y = node.y;
    in.theta = node.theta;
    in.g = node.g;
    in.steering = node.steering;
    in.cos_theta = c;
    in.sin_theta = sn;
    // (0 adds nothing: the sum is the same double.)
    in.to_forward = node.direction < 0 ? options.gear_switch_penalty : 0.0;
    in.to_backward = node.direction > 0 ? options.gear_switch_penalty : 0.0;
    in.steering_change_weight = options.steering_change_weight;
    in.inv_bin = inv_bin;
    in.inv_heading_bin = inv_heading_bin;
    in.heading_bins = options.heading_bins;
    in.box_x0 = static_cast<double>(bins.dense_x0());
    in.box_y0 = static_cast<double>(bins.dense_y0());
    in.box_nx = static_cast<double>(bins.dense_nx());
    in.box_ny = static_cast<double>(bins.dense_ny());
    const hybrid_astar_detail::ChildKernelArrays arrays{
        table.dx.data(),  table.dy.data(),  table.dtheta.data(),  table.base_cost.data(), table.steering.data(),
        table.forward.data(), children.x.data(), children.y.data(), children.theta.data(), children.g.data(),
        children.slot.data()};
    const std::size_t count = table.dx.size();
    hybrid_astar_detail::ComputeChildren(in, count, arrays);
    if (!(table.max_abs_dtheta < kPi)) {
      // A heading change of half a turn or more (a tight turn on a long primitive): the kernel's
      // wrap does not cover it, so wrap and bin each child here.
      for (std::size_t k = 0; k < count; ++k) {
        children.theta[k] = WrapAngle(node.theta + table.dtheta[k]);
        children.slot[k] = SlotOfChild(k);
      }
    }
  }
  // Child k's dense slot as BinOf and BinIndex::Slot give it, as the kernel stores it (-1 when
  // hashed).
  double SlotOfChild(std::size_t k) const {
    const Bin b = BinOf(children.x[k], children.y[k], children.theta[k]);
    const std::size_t slot = bins.Slot(b.ix, b.iy, b.it);
    return slot == BinIndex::kNoSlot ? -1.0 : static_cast<double>(slot);
  }
  // The cost g of child k's bin when the bin is in use, otherwise +infinity (see BinRecord).
  double SlotCost(std::size_t k) const {
    assert(children.slot[k] == SlotOfChild(k) && "the child kernel's bin differs from BinOf's");
    const double slot = children.slot[k];
    if (slot >= 0.0) return bins.CostAt(static_cast<std::size_t>(slot));
    const Bin b = BinOf(children.x[k], children.y[k], children.theta[k]);
    const BinRecord* r = bins.Find(b.ix, b.iy, b.it);
    return r ? r->g : std::numeric_limits<double>::infinity();
  }
  // Child k's bin record, put in use (g = +infinity, node = -1) when it was not.
  BinRecord* SlotRecord(std::size_t k) {
    const double slot = children.slot[k];
    if (slot >= 0.0) return bins.AtSlot(static_cast<std::size_t>(slot));
    return GetBin(children.x[k], children.y[k], children.theta[k]);
  }
  // A pose's bin, put in use (g = +infinity, node = -1) when it was not.
  BinRecord* GetBin(double x, double y, double theta) {
    const Bin b = BinOf(x, y, theta);
    bool inserted;
    return bins.FindOrInsert(b.ix, b.iy, b.it, &inserted);
  }

  // Forgets every bin; the dense part of the index covers the map's bounding box.
  void ResetBins(const MapBounds& bounds) {
    double lo_x = bounds.origin.x(), hi_x = lo_x, lo_y = bounds.origin.y(), hi_y = lo_y;
    for (const Eigen::Vector2d& corner :
         {Eigen::Vector2d(bounds.width_m, 0.0), Eigen::Vector2d(0.0, bounds.height_m),
          Eigen::Vector2d(bounds.width_m, bounds.height_m)}) {
      const Eigen::Vector2d p = bounds.origin.Transform(corner);
      lo_x = std::min(lo_x, p.x());
      hi_x = std::max(hi_x, p.x());
      lo_y = std::min(lo_y, p.y());
      hi_y = std::max(hi_y, p.y());
    }
    const double ix0 = std::floor(lo_x * inv_bin), iy0 = std::floor(lo_y * inv_bin);
    const double nx = std::floor(hi_x * inv_bin) - ix0 + 1.0, ny = std::floor(hi_y * inv_bin) - iy0 + 1.0;
    if (!(nx * ny <= 1e12 && std::abs(ix0) < 1e12 && std::abs(iy0) < 1e12)) {  // far beyond any dense array
      bins.Reset(0, 0, 0, 0, options.heading_bins);
      return;
    }
    bins.Reset(static_cast<std::int64_t>(ix0), static_cast<std::int64_t>(iy0), static_cast<std::int64_t>(nx),
               static_cast<std::int64_t>(ny), options.heading_bins);
  }

  // The (x, y) bin edge on a map of this resolution (HybridAStar::XyBinFor).
  double XyBinFor(double resolution_m) const {
    const double edge =
        options.xy_bin_m > 0.0 ? options.xy_bin_m : 0.5 * std::max(model.wheelbase_m, options.max_arc_length_m);
    return SnapToResolution(edge, resolution_m);
  }

  // The motions' sampling step on a map of these bounds.
  double CollisionStep(const MapBounds& bounds) const {
    return std::min(options.collision_step_m, 0.5 * bounds.resolution_m);
  }

  // kFound when the start and the goal lie on the map and the vehicle is free at both (the
  // start's clearance in *start_clearance unless it is null); otherwise the failure, described
  // in *why.
  HybridAStarStatus CheckEndpoints(const CollisionChecker& c, const MapBounds& bounds, double* start_clearance,
                                   std::string* why) {
    if (!bounds.Contains(start.x(), start.y())) {
      *why = "the start position lies outside the map";
      return HybridAStarStatus::kStartOutsideMap;
    }
    if (!bounds.Contains(goal.x(), goal.y())) {
      *why = "the goal position lies outside the map";
      return HybridAStarStatus::kGoalOutsideMap;
    }
    ++checks;
    const double clearance = c.FreeDistance(start);
    if (start_clearance) *start_clearance = clearance;
    if (!(clearance >= 0.0)) {  // (a NaN answer counts as a collision too)
      *why = "the vehicle collides at the start pose";
      return HybridAStarStatus::kStartInCollision;
    }
    ++checks;
    if (!(c.FreeDistance(goal) >= 0.0)) {
      *why = "the vehicle collides at the goal pose";
      return HybridAStarStatus::kGoalInCollision;
    }
    return HybridAStarStatus::kFound;
  }

  // The 2-D field of the kAdmissible and kObstacleAware heuristics, from the current checker.
  void BuildObstacleField(const MapBounds& bounds) {
    if (options.heuristic == HybridAStarHeuristic::kAdmissible)
      obstacle.Build(*checker, bounds, bin_m, goal);
    else if (options.heuristic == HybridAStarHeuristic::kObstacleAware)
      obstacle.Build(*checker, bounds, SnapToResolution(options.heuristic_cell_m, bounds.resolution_m), goal);
  }

  double Heuristic(double x, double y, double theta) const {
    if (options.heuristic == HybridAStarHeuristic::kPaper)
      return heuristic_scale * std::sqrt((x - goal.x()) * (x - goal.x()) + (y - goal.y()) * (y - goal.y()));
    if (options.heuristic == HybridAStarHeuristic::kObstacleAware) return heuristic_scale * obstacle.Distance(x, y);
    const double planar = obstacle.Lookup(x, y);
    if (!std::isfinite(planar)) return planar;
    const double lambda = std::min(options.forward_weight, options.backward_weight);
    return options.tie_breaking * lambda * std::max(planar, rs.Distance(Pose2(x, y, theta), goal));
  }

  // True when the shortest Reeds–Shepp path from `from` to the goal is collision-free (checked
  // along its arcs at `step`, reverse segments only when allowed); it is then `*path`. A path no
  // longer than the shot bound's lower bound cannot pass the check and is not traced — nor
  // computed when *distance_bound, an upper bound on its length (the Reeds–Shepp distance obeys
  // the triangle inequality, and a primitive is a path the car can drive), already shows it short.
  // (The computed lengths obey it up to rounding, ~1e-14 m, far below the bound's spare hop.)
  // *distance_bound becomes the shot's length when it is computed.
  bool ShotIsFree(const Pose2& from, double step, ReedsSheppPath* path, double* distance_bound) {
    const double lower = shot_bound_built ? shot_bound.Lower(from.x(), from.y()) : -1.0;
    if (*distance_bound <= lower) {
      ++totals.analytic_shots_bounded;
      return false;
    }
    // A path no longer than the bound ends the computation at once: the shortest is no longer.
    // (Before the bound is built, lower = -1 stops nothing.)
    bool within = false;
    *path = rs.ShortestUnlessWithin(from, goal, lower, &within);
    if (!path->valid()) return false;
    *distance_bound = std::min(*distance_bound, path->length_m);
    if (within || path->length_m <= lower) {
      ++totals.analytic_shots_bounded;
      return false;
    }
    bool free = true;
    Pose2 q = from;
    for (int i = 0; free && i < path->num_segments; ++i) {
      const double len = path->segments[static_cast<std::size_t>(i)].length_m;
      free = (len >= -1e-9 || options.allow_reverse) && TraceArc(q, path->Curvature(i), len, step);
      q = PropagateArc(q, path->Curvature(i), len);
    }
    return free;
  }

  // The first node on the chain from the start to `last` whose motion from its parent, traced
  // in an earlier map epoch, collides in this one; -1 when every motion is free now. A motion is
  // checked as an expansion would trace it now (its ray from a fresh check of the parent's pose),
  // so that the answer is the one the search itself would give on the current map; each motion
  // found free is marked with the epoch and not traced again.
  int FirstStaleOnChain(int last) {
    chain.clear();
    for (int n = last; n >= 0; n = nodes[static_cast<std::size_t>(n)].parent) chain.push_back(n);
    for (std::size_t k = chain.size() - 1; k-- > 0;) {
      const Node& parent = nodes[static_cast<std::size_t>(chain[k + 1])];
      Node& child = nodes[static_cast<std::size_t>(chain[k])];
      if (child.epoch == epoch) continue;
      const auto primitive = static_cast<std::size_t>(child.primitive);
      const Ray& ray = rays[static_cast<std::size_t>(primitive_ray[primitive])];
      const int end = ray.end_sample[static_cast<std::size_t>(primitive_rank[primitive])];
      const double c = std::cos(parent.theta), sn = std::sin(parent.theta);
      const double d = checker->FreeDistance(parent.x, parent.y, c, sn);
      ++checks;
      const double certified = std::max(parent.clearance, d);  // as the expansion's first ray
      if (TraceRay(ray, parent.x, parent.y, c, sn, certified, end + 1) <= end) return chain[k];
      child.epoch = epoch;
    }
    return -1;
  }

  // A way to the goal through node `last` counts only once every motion on it is free on the
  // current map; otherwise its first colliding node and all grown from it leave the search, and
  // this returns false.
  bool ChainStillFree(int last) {
    if (epoch == 0) return true;  // no map change since the Plan
    const int first_stale = FirstStaleOnChain(last);
    if (first_stale < 0) return true;
    StaleSubtree(first_stale);
    ++totals.stale_paths_dropped;
    return false;
  }

  // Takes node `root` and every node grown from it out of the search: each is marked stale
  // (skipped when the open list hands it out) and the bin it holds is free again, so that a
  // motion that avoids the new obstacle can take it.
  void StaleSubtree(int root) {
    constexpr std::int8_t kUnknown = 0, kKept = 1, kStale = 2;
    subtree_state.assign(nodes.size(), kUnknown);
    subtree_state[static_cast<std::size_t>(root)] = kStale;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      // Up to the first node whose fate is known (or past the start), then that fate all the way
      // down: every node is walked over once. (Parents are expanded nodes, never updated, so the
      // chains have no cycles.)
      int top = static_cast<int>(i);
      while (top >= 0 && subtree_state[static_cast<std::size_t>(top)] == kUnknown)
        top = nodes[static_cast<std::size_t>(top)].parent;
      const std::int8_t fate = top < 0 ? kKept : subtree_state[static_cast<std::size_t>(top)];
      for (int n = static_cast<int>(i); n != top; n = nodes[static_cast<std::size_t>(n)].parent)
        subtree_state[static_cast<std::size_t>(n)] = fate;
    }
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      Node& n = nodes[i];
      if (subtree_state[i] != kStale || n.stale) continue;
      n.stale = true;
      BinRecord* bin = GetBin(n.x, n.y, n.theta);
      if (bin->node == static_cast<std::int32_t>(i)) {
        bin->g = std::numeric_limits<double>::infinity();
        bin->node = -1;
      }
    }
  }

  // Expands nodes until the goal, an empty open list or this call's budget; fills `result`.
  void Search(Clock::time_point t0, const CancelPredicate& cancel, HybridAStarResult* result);
  // Plan, with its time budget counted from t0.
  HybridAStarResult PlanFrom(Clock::time_point t0, const Pose2& start, const Pose2& goal, const CollisionChecker& checker,
                             const CancelPredicate& cancel);

  bool InGoalTolerance(const Node& n) const {
    const double dx = n.x - goal.x(), dy = n.y - goal.y(), tolerance = options.goal_position_tolerance_m;
    // Almost every node is far from the goal: the squared distance says so without the library's
    // hypot, with a margin far above its rounding, and the exact test decides the rest.
    if (dx * dx + dy * dy > 1.000001 * tolerance * tolerance) return false;
    return std::hypot(dx, dy) <= tolerance && std::abs(AngleDiff(n.theta, goal.theta())) <= options.goal_heading_tolerance_rad;
  }

  // Cost of a Reeds–Shepp shot under the paper's cost, following a node with steering phi_t.
  double ShotCost(const ReedsSheppPath& path, double phi_t, int direction) const {
    double cost = 0.0, steer = phi_t;
    int dir = direction;
    for (int i = 0; i < path.num_segments; ++i) {
      const double len = path.segments[static_cast<std::size_t>(i)].length_m;
      if (std::abs(len) < 1e-9) continue;
      const double delta = model.SteeringOfCurvature(path.Curvature(i));
      const int d = len > 0.0 ? 1 : -1;
      cost += (d > 0 ? options.forward_weight : options.backward_weight) * std::abs(len) +
              options.steering_weight * std::abs(delta) * std::abs(len) +
              options.steering_change_weight * std::abs(delta - steer);
      if (dir != 0 && d != dir) cost += options.gear_switch_penalty;
      steer = delta;
      dir = d;
    }
    return cost;
  }

  void AppendPrimitive(const Node& parent, const Node& child, Path* path) const {
    const MotionPrimitive& p = primitives[static_cast<std::size_t>(child.primitive)];
    const Direction dir = p.direction();
    path->poses.back().direction = dir;
    const Pose2 from(parent.x, parent.y, parent.theta);
    const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(p.arc_length_m) / options.path_spacing_m - 1e-9)));
    for (int k = 1; k < steps; ++k)
      path->poses.push_back({PropagateArc(from, p.curvature_per_m, p.arc_length_m * k / steps), dir});
    path->poses.push_back({Pose2(child.x, child.y, child.theta), dir});
  }

  void Finish(int last, const ReedsSheppPath* shot, const Pose2& start, HybridAStarResult* result) {
    chain.clear();
    for (int n = last; n >= 0; n = nodes[static_cast<std::size_t>(n)].parent) chain.push_back(n);
    std::reverse(chain.begin(), chain.end());
    Path& path = result->path;
    path.poses.clear();
    path.poses.push_back({start, Direction::kForward});
    double length = 0.0;
    for (std::size_t k = 1; k < chain.size(); ++k) {
      const Node& child = nodes[static_cast<std::size_t>(chain[k])];
      AppendPrimitive(nodes[static_cast<std::size_t>(chain[k - 1])], child, &path);
      length += std::abs(primitives[static_cast<std::size_t>(child.primitive)].arc_length_m);
    }
    const Node& end = nodes[static_cast<std::size_t>(last)];
    double cost = end.g;
    if (shot) {
      const Pose2 from(end.x, end.y, end.theta);
      std::vector<PathPose> tail;
      ReedsShepp::Sample(from, *shot, options.path_spacing_m, false, &tail);
      for (int i = 0; i < shot->num_segments; ++i) {
        const double len = shot->segments[static_cast<std::size_t>(i)].length_m;
        if (std::abs(len) >= 1e-9) {
          path.poses.back().direction = len > 0.0 ? Direction::kForward : Direction::kReverse;
          break;
        }
      }
      path.poses.insert(path.poses.end(), tail.begin(), tail.end());
      length += shot->length_m;
      cost += ShotCost(*shot, end.steering, end.direction);
      result->statistics.goal_by_analytic_shot = true;
    }
    if (path.poses.size() >= 2) path.poses.back().direction = path.poses[path.poses.size() - 2].direction;
    result->statistics.path_length_m = length;
    result->statistics.path_cost = cost;
    result->statistics.direction_changes = static_cast<int>(path.Cusps().size());
    const Pose2& final_pose = path.poses.back().pose;
    result->statistics.final_position_error_m = Distance(final_pose, goal);
    result->statistics.final_heading_error_rad = std::abs(AngleDiff(final_pose.theta(), goal.theta()));
    result->status = HybridAStarStatus::kFound;
    std::ostringstream os;
    os << "path of " << length << " m with " << result->statistics.direction_changes << " direction change(s)"
       << (shot ? ", ending with a Reeds-Shepp shot" : ", ending within the goal tolerance");
    result->message = os.str();
  }
};

HybridAStar::HybridAStar(const AckermannModel& model) : HybridAStar(model, Options()) {}

HybridAStar::HybridAStar(const AckermannModel& model, const Options& options) {
  std::string why;
  if (!model.IsValid(&why)) throw std::invalid_argument("HybridAStar: " + why);
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  impl_ = std::make_unique<Impl>(model, options);
}

HybridAStar::~HybridAStar() = default;
HybridAStar::HybridAStar(HybridAStar&&) noexcept = default;
HybridAStar& HybridAStar::operator=(HybridAStar&&) noexcept = default;

const HybridAStar::Options& HybridAStar::options() const { return impl_->options; }
const AckermannModel& HybridAStar::model() const { return impl_->model; }
const std::vector<MotionPrimitive>& HybridAStar::primitives() const { return impl_->primitives; }
double HybridAStar::XyBinFor(double resolution_m) const { return impl_->XyBinFor(resolution_m); }

HybridAStarResult HybridAStar::Plan(const Pose2& start, const Pose2& goal, const CollisionChecker& checker,
                                    const CancelPredicate& cancel) {
  return impl_->PlanFrom(Clock::now(), start, goal, checker, cancel);
}

HybridAStarResult HybridAStar::Impl::PlanFrom(Clock::time_point t0, const Pose2& start, const Pose2& goal,
                                              const CollisionChecker& checker, const CancelPredicate& cancel) {
  Impl& s = *this;
  const Options& o = s.options;
  s.resumable = false;
  HybridAStarResult result;
  auto fail = [&](HybridAStarStatus status, const std::string& message) {
    result.status = status;
    result.message = message;
    result.statistics.planning_time_s = SecondsSince(t0);
    result.statistics.collision_checks = s.checks;
    return result;
  };

  if (!start.IsFinite()) return fail(HybridAStarStatus::kInvalidInput, "the start pose is not finite");
  if (!goal.IsFinite()) return fail(HybridAStarStatus::kInvalidInput, "the goal pose is not finite");
  const MapBounds bounds = checker.Bounds();
  if (!bounds.IsUsable())
    return fail(HybridAStarStatus::kInvalidInput, "the collision checker's map bounds are empty or not finite");
  s.checker = &checker;
  s.checker_revision = checker.Revision();
  s.epoch = 0;
  s.start = start;
  s.goal = goal;
  s.checks = 0;
  double start_clearance = 0.0;
  std::string why;
  const HybridAStarStatus endpoints = s.CheckEndpoints(checker, bounds, &start_clearance, &why);
  if (endpoints != HybridAStarStatus::kFound) return fail(endpoints, why);

  const double step = s.CollisionStep(bounds);
  s.PrepareRays(step);
  s.bin_m = s.XyBinFor(bounds.resolution_m);
  s.inv_bin = 1.0 / s.bin_m;
  s.inv_heading_bin = o.heading_bins / kTwoPi;
  s.start_shot_tried = false;
  s.shot_bound_built = false;
  if (o.heuristic != HybridAStarHeuristic::kPaper && o.analytic_shot_interval > 0) {
    // The 2-D field costs milliseconds; a free shot from the start makes it unnecessary.
    ReedsSheppPath shot;
    s.start_shot_tried = true;
    s.totals = HybridAStarStatistics();
    s.totals.analytic_shots = 1;
    s.totals.nodes_generated = 1;
    double unused_bound = std::numeric_limits<double>::infinity();
    if (s.ShotIsFree(start, step, &shot, &unused_bound)) {
      s.nodes.clear();
      Node n;
      n.x = start.x();
      n.y = start.y();
      n.theta = start.theta();
      s.nodes.push_back(n);
      result.statistics = s.totals;
      s.Finish(0, &shot, start, &result);
      result.statistics.collision_checks = s.checks;
      result.statistics.planning_time_s = SecondsSince(t0);
      return result;
    }
  }
  s.BuildObstacleField(bounds);
  if ((o.heuristic == HybridAStarHeuristic::kAdmissible && !std::isfinite(s.obstacle.Lookup(start.x(), start.y()))) ||
      (o.heuristic == HybridAStarHeuristic::kObstacleAware && !std::isfinite(s.obstacle.Distance(start.x(), start.y()))))
    return fail(HybridAStarStatus::kNoPath, "the goal cannot be reached: obstacles separate it from the start");

  s.nodes.clear();
  s.open.Clear();
  s.ResetBins(bounds);
  {
    Node n;
    n.x = start.x();
    n.y = start.y();
    n.theta = start.theta();
    n.g = 0.0;
    n.clearance = start_clearance;
    s.nodes.push_back(n);
    BinRecord* bin = s.GetBin(n.x, n.y, n.theta);
    bin->g = n.g;
    bin->node = 0;
    s.open.Push(s.Heuristic(n.x, n.y, n.theta), n.g, 0);
    result.statistics.nodes_generated = 1;
    result.statistics.analytic_shots = s.start_shot_tried ? 1 : 0;
  }

  s.totals = result.statistics;
  s.Search(t0, cancel, &result);
  return result;
}

bool HybridAStar::CanResume() const { return impl_->resumable; }
const Pose2& HybridAStar::search_start() const { return impl_->start; }
const Pose2& HybridAStar::search_goal() const { return impl_->goal; }

HybridAStarResult HybridAStar::Resume(const CollisionChecker& checker, const CancelPredicate& cancel) {
  const auto t0 = Clock::now();
  Impl& s = *impl_;
  if (!s.resumable) {
    HybridAStarResult result;
    result.message = "Resume: no search to continue (the last one did not run out of its budget)";
    return result;
  }
  const MapBounds bounds = checker.Bounds();
  if (!bounds.IsUsable()) {
    HybridAStarResult result;
    result.message = "Resume: the collision checker's map bounds are empty or not finite";
    return result;  // still resumable with a usable checker
  }
  // Unless the checker promises the same answers (an unchanged non-zero revision), the map may
  // have changed: nothing measured on the old one lets a ray skip samples any more — not the
  // nodes' certified clearances (a ray traced from here on starts from a fresh check of its
  // node's pose), nor the rays' sampling, nor the 2-D field. (A fresh check can differ from a
  // certified skip, so the search then need not decide as an uninterrupted one would.)
  const std::uint64_t revision = checker.Revision();
  const bool unchanged = revision != 0 && revision == s.checker_revision;
  s.checker = &checker;
  s.checker_revision = revision;
  s.shot_bound_built = false;
  if (!unchanged) {
    if (++s.epoch == 0) {  // (after 2^32 changes) no node may look traced in the new epoch
      for (Node& n : s.nodes) n.epoch = 0;
      s.epoch = 1;
    }
    // The start and the goal on the new map first.
    std::string why;
    const HybridAStarStatus endpoints = s.CheckEndpoints(checker, bounds, nullptr, &why);
    if (endpoints != HybridAStarStatus::kFound) {
      HybridAStarResult result;
      result.status = endpoints;
      result.message = "Resume: on the updated map " + why;
      result.statistics = s.totals;
      result.statistics.collision_checks = s.checks;
      result.statistics.planning_time_s = SecondsSince(t0);
      s.resumable = false;
      return result;
    }
    for (Node& n : s.nodes) n.clearance = 0.0;
    s.PrepareRays(s.CollisionStep(bounds));
    s.BuildObstacleField(bounds);
  }
  HybridAStarResult result;
  s.Search(t0, cancel, &result);
  if (result.status == HybridAStarStatus::kNoPath && s.epoch != 0) {
    // The open list ran dry on a map that changed during the search. Nodes grown through what
    // is now an obstacle held bins, and the motions they turned away were never made again, so
    // this search cannot tell: only a fresh one, on the current map, may say "no path". It runs
    // within what is left of this call's time budget and a fresh expansion budget.
    const int dropped = s.totals.stale_paths_dropped;
    result = s.PlanFrom(t0, s.start, s.goal, checker, cancel);
    result.statistics.stale_paths_dropped += dropped;
    result.message = "started afresh on the updated map (the resumed search ran dry): " + result.message;
  }
  return result;
}

void HybridAStar::Impl::Search(Clock::time_point t0, const CancelPredicate& cancel, HybridAStarResult* out) {
  Impl& s = *this;
  const Options& o = s.options;
  HybridAStarResult& result = *out;
  const double step = s.rays_step;
  s.resumable = false;
  const int expansions_before = s.totals.expansions;
  HybridAStarStatistics& stats = s.totals;
  int found = -1;
  ReedsSheppPath shot;
  bool found_by_shot = false;
  bool check_clock = false;
  while (true) {
    const int expanded = stats.expansions - expansions_before;
    if (expanded >= o.max_expansions) {
      result.status = HybridAStarStatus::kBudgetExhausted;
      result.message = "the expansion budget (max_expansions = " + std::to_string(o.max_expansions) + ") ran out";
      break;
    }
    if ((expanded & 31) == 31 || check_clock) {
      check_clock = false;
      if (SecondsSince(t0) > o.max_planning_time_s) {
        result.status = HybridAStarStatus::kBudgetExhausted;
        result.message = "the time budget (max_planning_time_s) ran out";
        break;
      }
      if (cancel && cancel()) {
        result.status = HybridAStarStatus::kCancelled;
        result.message = "the cancel predicate stopped the search";
        break;
      }
    }
    const int current = s.open.Pop();
    if (current < 0) {
      result.status = HybridAStarStatus::kNoPath;
      result.message = "the search space is exhausted: no path at this discretisation";
      break;
    }
    Node node = s.nodes[static_cast<std::size_t>(current)];
    if (node.stale) continue;  // grown through a motion that collides on the updated map
    s.GetBin(node.x, node.y, node.theta)->g = -std::numeric_limits<double>::infinity();  // closed
    if (s.InGoalTolerance(node)) {
      if (!s.ChainStillFree(current)) {
        check_clock = true;  // a drop costs a pass over the nodes: the budget is looked at now
        continue;
      }
      found = current;
      break;
    }
    if (o.analytic_shot_interval > 0 && stats.expansions % o.analytic_shot_interval == 0) {
      // (The start node's shot was already tried, and failed, before the 2-D field was built.)
      const bool tried = stats.expansions == 0 && s.start_shot_tried;
      if (!tried) {
        ++stats.analytic_shots;
        if (s.ShotIsFree(Pose2(node.x, node.y, node.theta), step, &shot, &node.goal_distance_bound)) {
          if (!s.ChainStillFree(current)) {
            check_clock = true;
            continue;
          }
          found = current;
          found_by_shot = true;
          break;
        }
        if (o.bound_analytic_shots && !s.shot_bound_built && stats.analytic_shots >= kShotsBeforeBound) {
          // A search that long is likely to fail many more shots: bound them (a few per cent of
          // the search so far, and never part of a short one).
          // 0.5 m cells (the bins, when smaller), a whole number of map cells.
          const MapBounds bounds = s.checker->Bounds();
          s.shot_bound.Build(*s.checker, bounds, SnapToResolution(std::min(0.5, s.bin_m), bounds.resolution_m), step,
                             s.goal);
          s.shot_bound_built = true;
        }
      }
    }
    ++stats.expansions;

    const double c = std::cos(node.theta), sn = std::sin(node.theta);
    s.ComputeChildren(node, c, sn);
    Children& ch = s.children;
    // The node's clearance as its parent's trace certified it has shrunk with the distance from
    // that trace's last check; before the first ray is traced the node's own pose is checked
    // once, and the larger of the two lets every ray skip further (children of the flood are
    // mostly in the open: wall50 makes 8 % fewer checks). The rays' decisions stand on the same
    // guarantee either way (a skipped sample is free for the exact body).
    double clearance = node.clearance;
    bool clearance_fresh = false;
    for (const Ray& ray : s.rays) {
      // The ray's children first: when none of them could enter or improve its bin (almost
      // always inside a region the search has filled), the ray needs no collision check, and
      // it needs one only up to the end of the longest child that could. This only saves work:
      // the loop below decides exactly as it would after a full trace (a child that cannot
      // improve its bin now cannot after its siblings, which only lower bins' costs).
      const std::size_t count = ray.primitives.size();
      const auto first = static_cast<std::size_t>(ray.first_child);
      std::size_t needed = 0;  // children 0 .. needed - 1 (ascending length) are looked at
      for (std::size_t j = count; j > 0 && needed == 0; --j)
        if (ch.g[first + j - 1] < s.SlotCost(first + j - 1)) needed = j;
      if (needed == 0) continue;
      if (!clearance_fresh) {
        clearance_fresh = true;
        const double d = s.checker->FreeDistance(node.x, node.y, c, sn);
        ++s.checks;
        if (d > clearance) clearance = d;
      }
      const int free_count =
          s.TraceRay(ray, node.x, node.y, c, sn, clearance, ray.end_sample[needed - 1] + 1);
      for (std::size_t j = 0; j < needed; ++j) {
        if (ray.end_sample[j] >= free_count) break;
        const std::size_t k = first + j;
        const double x = ch.x[k], y = ch.y[k], theta = ch.theta[k], g = ch.g[k];
        BinRecord* bin = s.SlotRecord(k);
        // Closed or unreachable (g = -inf), or already reached at no higher cost.
        if (!(g < bin->g)) continue;
        const double h = s.Heuristic(x, y, theta);
        const bool is_new = bin->node < 0;
        if (is_new && !std::isfinite(h)) {  // the 2-D search says the goal is unreachable from here
          bin->g = -std::numeric_limits<double>::infinity();
          continue;
        }
        if (is_new) {
          bin->node = static_cast<std::int32_t>(s.nodes.size());
          s.nodes.emplace_back();
        }
        // A new node, or the bin's open node moved to this cheaper pose.
        Node& n = s.nodes[static_cast<std::size_t>(bin->node)];
        n.x = x;
        n.y = y;
        n.theta = theta;
        n.g = g;
        n.steering = s.table.steering[k];
        n.clearance = s.end_clearance[j];
        n.parent = current;
        n.primitive = ray.primitives[j];
        n.goal_distance_bound =
            node.goal_distance_bound + std::abs(s.primitives[static_cast<std::size_t>(n.primitive)].arc_length_m);
        n.direction = static_cast<std::int8_t>(ray.direction);
        n.epoch = s.epoch;
        bin->g = g;
        if (is_new) {
          s.open.Push(g + h, g, bin->node);
          ++stats.nodes_generated;
        } else {
          s.open.Update(g + h, g, bin->node);
        }
      }
    }
  }

  result.statistics = stats;  // Finish adds the path's figures
  if (found >= 0) s.Finish(found, found_by_shot ? &shot : nullptr, s.start, &result);
  if (o.record_search_tree) {
    for (const Node& n : s.nodes) {
      if (n.parent < 0 || n.stale) continue;  // (a stale node's motion may cross a new obstacle)
      const Node& p = s.nodes[static_cast<std::size_t>(n.parent)];
      result.search_tree.push_back({Pose2(p.x, p.y, p.theta), Pose2(n.x, n.y, n.theta),
                                    n.direction > 0 ? Direction::kForward : Direction::kReverse});
    }
  }
  if (result.status == HybridAStarStatus::kBudgetExhausted) s.resumable = true;
  result.statistics.collision_checks = s.checks;
  result.statistics.planning_time_s = SecondsSince(t0);
}

}  // namespace rteb
