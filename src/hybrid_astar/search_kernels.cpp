#include "search_kernels.hpp"

#include <cmath>

#include "rteb/core/angle.hpp"
#include "rteb/core/cpu_dispatch.hpp"

// The floor below relies on (v + K) - K being computed as written, which -ffast-math's
// reassociation would fold to v (and the slots would then be fractions, out of the index).
#if defined(__FAST_MATH__)
#error "search_kernels.cpp must not be compiled with -ffast-math (CMakeLists.txt adds -fno-fast-math)"
#endif

namespace rteb {
namespace hybrid_astar_detail {
namespace {

// floor(v) for |v| < 2^51 (other values give a meaningless number): adding and subtracting
// 1.5 * 2^52 rounds to the nearest integer exactly, and the comparison corrects it downwards —
// plain arithmetic, which vectorises where the baseline ISA has no rounding instruction.
RTEB_ALWAYS_INLINE double FloorOfSmall(double v) {
  constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52
  const double r = (v + kRound) - kRound;
  return r - (r > v ? 1.0 : 0.0);
}

// One loop over the children; the selects are written as selects between computed values, so
// that nothing in the loop branches.
RTEB_ALWAYS_INLINE void ChildrenBody(const ChildKernelInput& in, std::size_t count,
                                     const double* __restrict dx, const double* __restrict dy,
                                     const double* __restrict dtheta, const double* __restrict base,
                                     const double* __restrict steering, const double* __restrict forward,
                                     double* __restrict x, double* __restrict y, double* __restrict theta,
                                     double* __restrict g, double* __restrict slot) {
  const double px = in.x, py = in.y, ptheta = in.theta, pg = in.g, psteer = in.steering;
  const double c = in.cos_theta, s = in.sin_theta, w = in.steering_change_weight;
  const double to_forward = in.to_forward, to_backward = in.to_backward;
  const double inv = in.inv_bin, inv_heading = in.inv_heading_bin, headings = in.heading_bins;
  const double x0 = in.box_x0, y0 = in.box_y0, nx = in.box_nx, x1 = in.box_x0 + in.box_nx,
               y1 = in.box_y0 + in.box_ny;
  for (std::size_t k = 0; k < count; ++k) {
    const double cx = px + c * dx[k] - s * dy[k];
    const double cy = py + s * dx[k] + c * dy[k];
    const double t = ptheta + dtheta[k];
    // t - 2 pi, t + 2 pi (as t - (-2 pi), the same double) or t itself (t - 0 keeps -0): what
    // WrapAngle returns for t within a turn of (-pi, pi].
    const double turn = (t > kPi ? kTwoPi : 0.0) + (t <= -kPi ? -kTwoPi : 0.0);
    const double ct = t - turn;
    const double cg = pg + base[k] + w * std::abs(steering[k] - psteer);
    x[k] = cx;
    y[k] = cy;
    theta[k] = ct;
    g[k] = cg + (forward[k] > 0.5 ? to_forward : to_backward);
    // The bin, as BinOf: (ct + pi) * inv_heading is in [0, heading_bins], heading_bins wraps to 0.
    const double vx = cx * inv, vy = cy * inv;
    const double ft = FloorOfSmall((ct + kPi) * inv_heading);
    const double it = ft - (ft >= headings ? headings : 0.0);
    const double in_box = ((FloorOfSmall(vy) - y0) * nx + (FloorOfSmall(vx) - x0)) * headings + it;
    const bool dense = (vx >= x0) & (vx < x1) & (vy >= y0) & (vy < y1);
    slot[k] = dense ? in_box : -1.0;
  }
}

void ChildrenPortable(const ChildKernelInput& in, std::size_t count, const ChildKernelArrays& a) {
  ChildrenBody(in, count, a.dx, a.dy, a.dtheta, a.base_cost, a.steering, a.forward, a.x, a.y, a.theta, a.g, a.slot);
}

#if RTEB_X86_DISPATCH
__attribute__((target("avx2"))) void ChildrenAvx2(const ChildKernelInput& in, std::size_t count,
                                                  const ChildKernelArrays& a) {
  ChildrenBody(in, count, a.dx, a.dy, a.dtheta, a.base_cost, a.steering, a.forward, a.x, a.y, a.theta, a.g, a.slot);
}
#endif

}  // namespace

bool& ForcePortableSearchKernels() {
  static bool force = false;
  return force;
}

void ComputeChildren(const ChildKernelInput& in, std::size_t count, const ChildKernelArrays& a) {
#if RTEB_X86_DISPATCH
  if (CpuHasAvx2() && !ForcePortableSearchKernels()) {
    ChildrenAvx2(in, count, a);
    return;
  }
#endif
  ChildrenPortable(in, count, a);
}

}  // namespace hybrid_astar_detail
}  // namespace rteb
