// Private: the hybrid A* search's hottest loop — one expansion's children (pose, cost, dense
// bin slot) — written so that the compiler vectorises it, compiled for the baseline ISA and for
// AVX2 and chosen at run time (as the distance map's row kernels).
#pragma once

#include <cstddef>

namespace rteb {
namespace hybrid_astar_detail {

/// The parent node and the bin index's geometry, the same for every child of an expansion.
struct ChildKernelInput {
  double x, y, theta, g, steering;  // the parent node (theta in (-pi, pi])
  double cos_theta, sin_theta;      // of the parent's heading
  double to_forward, to_backward;   // the gear-switch penalty of a forward / a backward child
  double steering_change_weight;    // lambda_sc
  double inv_bin, inv_heading_bin;  // bins a metre and a radian
  double heading_bins;
  double box_x0, box_y0, box_nx, box_ny;  // the bin index's dense box (BinIndex::dense_*)
};

/// The child table's columns (per child k: its end pose relative to the parent, heading change,
/// cost before the steering-change term, steering, 1 if forward else 0) and the outputs.
struct ChildKernelArrays {
  const double *dx, *dy, *dtheta, *base_cost, *steering, *forward;
  double *x, *y, *theta, *g, *slot;
};

/// For k < count: x, y, theta (wrapped, exact for |dtheta| < pi: the caller re-wraps otherwise),
/// g = parent g + base_cost + lambda_sc |steering - parent steering| + the gear-switch penalty,
/// and slot = the dense slot ((iy - y0) nx + (ix - x0)) headings + it of the bin, or -1 when the
/// bin lies outside the dense box. Every operation is the scalar formula's, in its order, and
/// every slot term is an integer below 2^53, so the results are the same doubles in either
/// compilation.
void ComputeChildren(const ChildKernelInput& in, std::size_t count, const ChildKernelArrays& a);

/// Test hook: when set, the portable loops run even where AVX2 is available. Not thread-safe;
/// set it only while no search runs.
bool& ForcePortableSearchKernels();

}  // namespace hybrid_astar_detail
}  // namespace rteb
