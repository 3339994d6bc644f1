#include "rteb/hybrid_astar/collision_checker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rteb/core/cpu_dispatch.hpp"
#include "rteb/voronoi/distance_map.hpp"
#include "search_kernels.hpp"

#if RTEB_X86_DISPATCH
#include <immintrin.h>
#endif

namespace rteb {

bool CircleFootprintChecker::Options::IsValid(std::string* why) const {
  auto fail = [why](const std::string& msg) {
    if (why) *why = "CircleFootprintChecker::Options: " + msg;
    return false;
  };
  if (num_circles < 0) return fail("num_circles must be >= 0 (0 = choose from max_circle_excess_m)");
  if (num_circles > 64) return fail("num_circles must be <= 64");
  if (!(std::isfinite(max_circle_excess_m) && max_circle_excess_m > 0.0))
    return fail("max_circle_excess_m must be finite and > 0");
  if (!(std::isfinite(safety_margin_m) && safety_margin_m >= 0.0))
    return fail("safety_margin_m must be finite and >= 0");
  return true;
}

CircleFootprintChecker::CircleFootprintChecker(const DistanceMap& map, const Footprint& footprint,
                                               const Options& options)
    : map_(&map) {
  if (!map.built() || map.width() <= 0 || map.height() <= 0)
    throw std::invalid_argument("CircleFootprintChecker: the distance map is not built");
  bounds_.origin = map.origin();
  bounds_.width_m = map.width() * map.resolution();
  bounds_.height_m = map.height() * map.resolution();
  bounds_.resolution_m = map.resolution();
  error_m_ = std::sqrt(2.0) * map.resolution();
  Init(footprint, options);
}

CircleFootprintChecker::CircleFootprintChecker(const Field2D& clearance, const MapBounds& bounds,
                                               double clearance_error_m, const Footprint& footprint,
                                               const Options& options)
    : field_(&clearance), bounds_(bounds), error_m_(clearance_error_m) {
  if (!(std::isfinite(clearance_error_m) && clearance_error_m >= 0.0))
    throw std::invalid_argument("CircleFootprintChecker: clearance_error_m must be finite and >= 0");
  if (!(bounds.origin.IsFinite() && std::isfinite(bounds.width_m) && std::isfinite(bounds.height_m) &&
        bounds.width_m > 0.0 && bounds.height_m > 0.0 && std::isfinite(bounds.resolution_m) &&
        bounds.resolution_m > 0.0))
    throw std::invalid_argument(
        "CircleFootprintChecker: bounds must be finite with width_m, height_m and resolution_m > 0");
  Init(footprint, options);
}

void CircleFootprintChecker::Init(const Footprint& footprint, const Options& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  if (!footprint.IsValid(&why)) throw std::invalid_argument("CircleFootprintChecker: " + why);
  footprint_ = footprint;
  options_ = options;
  bounds_cos_ = std::cos(bounds_.origin.theta());
  bounds_sin_ = std::sin(bounds_.origin.theta());
  const int n = options.num_circles > 0 ? options.num_circles : footprint.CirclesForExcess(options.max_circle_excess_m);
  circles_ = footprint.CoveringCircles(n);
  for (const Circle& c : circles_) {
    if (c.center_m.y() != 0.0)  // FreeDistance relies on it
      throw std::logic_error("CircleFootprintChecker: a covering circle off the body's centre line");
  }
  // The circles' columns for the vector loop, padded to whole vectors with copies of the last
  // circle (a repeated circle changes no minimum).
  circle_x_.clear();
  circle_r_.clear();
  for (std::size_t k = 0; k < (circles_.size() + 3) / 4 * 4; ++k) {
    const Circle& c = circles_[std::min(k, circles_.size() - 1)];
    circle_x_.push_back(c.center_m.x());
    circle_r_.push_back(c.radius_m);
  }
  bounding_.center_m = {(footprint.front_m - footprint.rear_m) / 2.0, 0.0};
  bounding_.radius_m = std::hypot(footprint.length() / 2.0, footprint.width_m / 2.0);
  // The largest disc about the reference point that lies inside the body at every heading.
  inscribed_radius_m_ = std::max(0.0, std::min({footprint.front_m, footprint.rear_m, footprint.width_m / 2.0}));
}

double CircleFootprintChecker::Clearance(double x_m, double y_m) const {
  if (map_ != nullptr) return map_->ObstacleDistanceAt(x_m, y_m);
  return field_->Evaluate(x_m, y_m, nullptr);
}

double CircleFootprintChecker::InsideMargin(double x_m, double y_m) const {
  const double dx = x_m - bounds_.origin.x(), dy = y_m - bounds_.origin.y();
  const double lx = bounds_cos_ * dx + bounds_sin_ * dy, ly = -bounds_sin_ * dx + bounds_cos_ * dy;
  return std::min(std::min(lx, bounds_.width_m - lx), std::min(ly, bounds_.height_m - ly));
}

namespace {

// FreeDistance for the body at (u, v) with heading (c, s), all in the map's own frame (metres
// from its corner), with `clearance(cu, cv)` the field's value at a circle centre given in that
// frame — a centre on the map, as the circle's border margin has shown by then. The bounding
// circle first, then `covering()`, the covering circles' answer.
template <typename Clearance, typename Covering>
double FreeDistanceInMapFrame(double u, double v, double c, double s, const Circle& bounding, double width,
                              double height, double slack, const Clearance& clearance, const Covering& covering) {
  const double cu = u + c * bounding.center_m.x(), cv = v + s * bounding.center_m.x();
  const double margin = std::min(std::min(cu, width - cu), std::min(cv, height - cv));
  if (margin >= bounding.radius_m) {
    const double free = std::min(clearance(cu, cv) - slack, margin) - bounding.radius_m;
    if (free >= 0.0) return free;
  }
  return covering();
}

// The covering circles' answer, one circle after the other (they lie on the body's centre line:
// see Init): the first circle off the map or too close to an obstacle answers with its negative
// margin (a NaN pose with NaN), otherwise the least circle's free distance.
template <typename Clearance>
double CoveringFree(double u, double v, double c, double s, const std::vector<Circle>& circles, double width,
                    double height, double slack, const Clearance& clearance) {
  double free = 1e300;
  for (const Circle& circle : circles) {
    const double cu = u + c * circle.center_m.x(), cv = v + s * circle.center_m.x();
    const double margin = std::min(std::min(cu, width - cu), std::min(cv, height - cv)) - circle.radius_m;
    if (!(margin >= 0.0)) return margin;  // off the map (or a NaN pose: NaN, "may collide")
    const double d = std::min(clearance(cu, cv) - slack - circle.radius_m, margin);
    if (d < 0.0) return d;
    free = std::min(free, d);
  }
  return free;
}

#if RTEB_X86_DISPATCH
// CoveringFree with a distance map's table, four circles a step (`count` a multiple of 4; x and
// radius the circles' columns): the least of the circles' min(clearance - slack - radius,
// margin). When every circle is free that is the scalar loop's answer, the same double (each
// lane computes its formula, and a minimum does not depend on the order); otherwise it is
// negative, as the contract asks, though not necessarily the scalar loop's negative number. The
// pose must be finite (then no lane is NaN); a centre off the map is clamped onto it for its
// look-up, whose value then does not matter (its margin is already negative).
__attribute__((target("avx2"))) double CoveringFreeAvx2(double u, double v, double c, double s, const double* x,
                                                        const double* radius, std::size_t count, double width,
                                                        double height, double slack,
                                                        const DistanceMap::DistanceTable& table) {
  const __m256d vu = _mm256_set1_pd(u), vv = _mm256_set1_pd(v), vc = _mm256_set1_pd(c), vs = _mm256_set1_pd(s);
  const __m256d w = _mm256_set1_pd(width), h = _mm256_set1_pd(height), zero = _mm256_setzero_pd();
  const __m256d vslack = _mm256_set1_pd(slack), inv = _mm256_set1_pd(table.inv_resolution);
  const __m128i one = _mm_set1_epi32(1), stride = _mm_set1_epi32(table.stride);
  __m256d free = _mm256_set1_pd(1e300);
  for (std::size_t k = 0; k < count; k += 4) {
    const __m256d cx = _mm256_loadu_pd(x + k), r = _mm256_loadu_pd(radius + k);
    const __m256d cu = _mm256_add_pd(vu, _mm256_mul_pd(vc, cx));
    const __m256d cv = _mm256_add_pd(vv, _mm256_mul_pd(vs, cx));
    const __m256d margin = _mm256_sub_pd(
        _mm256_min_pd(_mm256_min_pd(cu, _mm256_sub_pd(w, cu)), _mm256_min_pd(cv, _mm256_sub_pd(h, cv))), r);
    // The look-up as DistanceMap::ObstacleDistanceOnMapFrame's (truncation, then the padding).
    const __m256d gx = _mm256_mul_pd(_mm256_min_pd(_mm256_max_pd(cu, zero), w), inv);
    const __m256d gy = _mm256_mul_pd(_mm256_min_pd(_mm256_max_pd(cv, zero), h), inv);
    const __m128i ix = _mm_add_epi32(_mm256_cvttpd_epi32(gx), one);
    const __m128i iy = _mm_add_epi32(_mm256_cvttpd_epi32(gy), one);
    const __m128i cell = _mm_add_epi32(_mm_mullo_epi32(iy, stride), ix);
    const __m256d clearance = _mm256_cvtps_pd(_mm_i32gather_ps(table.data, cell, 4));
    free = _mm256_min_pd(free, _mm256_min_pd(_mm256_sub_pd(_mm256_sub_pd(clearance, vslack), r), margin));
  }
  const __m128d pair = _mm_min_pd(_mm256_castpd256_pd128(free), _mm256_extractf128_pd(free, 1));
  return _mm_cvtsd_f64(_mm_min_sd(pair, _mm_unpackhi_pd(pair, pair)));
}
#endif

}  // namespace

double CircleFootprintChecker::FreeDistance(double x_m, double y_m, double cos_theta, double sin_theta) const {
  // The body in the map's own frame, transformed once: each circle then needs no rotation for
  // the border test, nor for a distance map's look-up.
  const double dx = x_m - bounds_.origin.x(), dy = y_m - bounds_.origin.y();
  const double u = bounds_cos_ * dx + bounds_sin_ * dy, v = -bounds_sin_ * dx + bounds_cos_ * dy;
  const double c = bounds_cos_ * cos_theta + bounds_sin_ * sin_theta;
  const double s = -bounds_sin_ * cos_theta + bounds_cos_ * sin_theta;
  const double slack = error_m_ + options_.safety_margin_m;
  if (map_ != nullptr) {
    // (On the map, where the look-up needs no clamping.)
    const auto clearance = [this](double cu, double cv) { return map_->ObstacleDistanceOnMapFrame(cu, cv); };
    return FreeDistanceInMapFrame(u, v, c, s, bounding_, bounds_.width_m, bounds_.height_m, slack, clearance, [&] {
#if RTEB_X86_DISPATCH
      // (A finite sum: every term is finite. An overflowing sum only takes the scalar loop.)
      const DistanceMap::DistanceTable table = map_->ObstacleDistanceTable();
      if (CpuHasAvx2() && !hybrid_astar_detail::ForcePortableSearchKernels() && std::isfinite(u + v + c + s) &&
          table.data != nullptr)
        return CoveringFreeAvx2(u, v, c, s, circle_x_.data(), circle_r_.data(), circle_x_.size(), bounds_.width_m,
                                bounds_.height_m, slack, table);
#endif
      return CoveringFree(u, v, c, s, circles_, bounds_.width_m, bounds_.height_m, slack, clearance);
    });
  }
  const auto clearance = [this](double cu, double cv) {
    const Eigen::Vector2d p = bounds_.origin.Transform({cu, cv});
    return field_->Evaluate(p.x(), p.y(), nullptr);
  };
  return FreeDistanceInMapFrame(u, v, c, s, bounding_, bounds_.width_m, bounds_.height_m, slack, clearance, [&] {
    return CoveringFree(u, v, c, s, circles_, bounds_.width_m, bounds_.height_m, slack, clearance);
  });
}

double CircleFootprintChecker::SweepFactor(double curvature_per_m) const {
  // A body point (px, py) moves with velocity (1 - kappa py, kappa px) per unit rear-axle speed;
  // the speed is largest at a corner.
  const double k = std::abs(curvature_per_m);
  const double reach_x = std::max(std::abs(footprint_.front_m), std::abs(footprint_.rear_m));
  return std::hypot(1.0 + k * footprint_.width_m / 2.0, k * reach_x);
}

bool CircleFootprintChecker::RegionBlocked(double x_m, double y_m, double radius_m) const {
  if (inscribed_radius_m_ <= 0.0) return false;
  if (InsideMargin(x_m, y_m) + radius_m < inscribed_radius_m_) return true;
  return Clearance(x_m, y_m) + error_m_ + radius_m < inscribed_radius_m_;
}

}  // namespace rteb
