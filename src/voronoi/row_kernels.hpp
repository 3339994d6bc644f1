#pragma once

// Private to rteb::voronoi: the per-row loops of DistanceMap's full build (column sweeps, the
// Voronoi edge test, d_obs in metres and the field). Each has a portable version and, on x86-64
// with GCC or Clang, an AVX2 version chosen at run time (same results bit for bit: integer
// arithmetic, and the same float operations in the same order, without FMA contraction).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rteb/core/occupancy_grid.hpp"
#include "site_distance_transform.hpp"

namespace rteb {
namespace voronoi_internal {

/// Squared distances below this are converted to metres by table lookup (SqrtTable).
inline constexpr std::int32_t kSqrtTableSize = 4096;

/// What the d_obs / field conversion needs.
struct FieldParams {
  const float* sqrt_table = nullptr;  ///< kSqrtTableSize entries: float(sqrt(double(i)) * resolution)
  double resolution = 1.0;
  float d_obs_max = 2.0f;
  float lambda = 1.0f;
  bool paper_falloff = true;
};

/// Fills `table` (kSqrtTableSize entries) for `resolution`.
void FillSqrtTable(double resolution, std::vector<float>* table);

/// Squared distance in cells^2 (kInfSq: none) to metres, rounded to float; the same value for
/// every squared distance as float(sqrt(double(sq)) * resolution).
float MetresOf(std::int32_t sq, const FieldParams& p);

/// The Voronoi field from d_obs (metres, as stored) and d_vor's squared distance in cells^2
/// (kInfSq: no diagram). The scalar reference of DistanceAndFieldRow.
float FieldOf(float d_obs, std::int32_t vor_sq, const FieldParams& p);

/// Column sweep from above for one row: the inner cells' flags (kSite or 0) from the grid row,
/// and out[x] = the nearest site row at or above (y when the cell is a site, else prev[x]).
void MarkObstacleRow(const CellState* cells, bool unknown_is_site, std::uint8_t* flags, const std::int32_t* prev,
                     std::int32_t* out, int w, int y);

/// nearest[x] = the closer to row y of stored[x] and running[x] (ties to the smaller row), then
/// running[x] = y when the cell is a site (flags & kSite), else unchanged. One of the two holds
/// the nearest site on one side of y (including y itself), the other strictly on the other side.
void CombineColumnRow(const std::int32_t* stored, std::int32_t* running, const std::uint8_t* flags, int w, int y,
                      std::int32_t* nearest);

/// Lau et al.'s Voronoi rule (without spur pruning) on `count` pairs of 4-adjacent inner cells
/// c_i = (x0 + i, yc) and n_i = c_i + (dx, dy), given their squared distances and labels:
/// mark_c[i] |= 1 when c_i is on the diagram by n_i, mark_n[i] |= 1 when n_i is by c_i.
void VoronoiEdges(const std::int32_t* sq_c, const Label* lab_c, const std::int32_t* sq_n, const Label* lab_n,
                  int count, int x0, int yc, int dx, int dy, std::uint8_t* mark_c, std::uint8_t* mark_n);

/// mark[x] |= other[x].
void OrMarks(std::uint8_t* mark, const std::uint8_t* other, int w);

/// A row of Voronoi sites from its marks: flags[x] = kSite or 0, and the column pass from below,
/// col[x] = y for a site, else below[x] (kNoRow when below is null: the last row).
void VoronoiSitesRow(const std::uint8_t* mark, std::uint8_t* flags, const std::int32_t* below, std::int32_t* col,
                     int w, int y);

/// One row of d_obs in metres and of the field, from the squared distances of both transforms.
void DistanceAndFieldRow(const std::int32_t* sq_obs, const std::int32_t* sq_vor, int w, const FieldParams& p,
                         float* dist, float* field);

}  // namespace voronoi_internal
}  // namespace rteb
