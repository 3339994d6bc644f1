#include "row_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#if RTEB_X86_DISPATCH
#include <immintrin.h>
#endif

namespace rteb {
namespace voronoi_internal {
namespace {

// The bodies are written once and compiled twice (portable and AVX2 wrappers below); the loops
// are simple enough for the compiler to vectorise in both.

RTEB_ALWAYS_INLINE void MarkObstacleRowBody(const CellState* __restrict cells, bool unknown_is_site,
                                            std::uint8_t* __restrict flags, const std::int32_t* __restrict prev,
                                            std::int32_t* __restrict out, int w, int y) {
  const auto* c = reinterpret_cast<const std::uint8_t*>(cells);
  const std::uint8_t occupied = static_cast<std::uint8_t>(CellState::kOccupied);
  // The unknown state blocks only when the policy says so; otherwise compare with a value no
  // cell has.
  const std::uint8_t unknown = unknown_is_site ? static_cast<std::uint8_t>(CellState::kUnknown) : occupied;
  for (int x = 0; x < w; ++x) {
    const bool site = c[x] == occupied || c[x] == unknown;
    flags[x] = site ? kSite : 0;
    out[x] = site ? y : prev[x];
  }
}

RTEB_ALWAYS_INLINE void CombineColumnRowBody(const std::int32_t* __restrict stored, std::int32_t* __restrict running,
                                             const std::uint8_t* __restrict flags, int w, int y,
                                             std::int32_t* __restrict nearest) {
  for (int x = 0; x < w; ++x) {
    const std::int32_t a = stored[x];
    const std::int32_t b = running[x];
    const std::int32_t da = a > y ? a - y : y - a;
    const std::int32_t db = b > y ? b - y : y - b;
    const std::int32_t lo = a < b ? a : b;
    nearest[x] = da < db ? a : (db < da ? b : lo);
    running[x] = (flags[x] & kSite) ? y : b;
  }
}

// Lau et al.'s rule for both cells of each pair at once (the rule is symmetric: c's "stability"
// |c - o_n|^2 - d_c^2 against n's |n - o_c|^2 - d_n^2). Unsigned arithmetic: for valid pairs
// (finite, non-zero distances) every quantity lies in [0, 2^31) — labels are within 32001 cells
// and a cell is never closer to another site than to its own — and for the other lanes the
// wrapped values are discarded.
RTEB_ALWAYS_INLINE void VoronoiEdgesBody(const std::int32_t* __restrict sq_c, const Label* __restrict lab_c,
                                         const std::int32_t* __restrict sq_n, const Label* __restrict lab_n,
                                         int count, int x0, int yc, int dx, int dy, std::uint8_t* __restrict mark_c,
                                         std::uint8_t* __restrict mark_n) {
  for (int i = 0; i < count; ++i) {
    const std::int32_t a = sq_c[i];
    const std::int32_t b = sq_n[i];
    const bool valid = (a != 0) & (a != kInfSq) & (b != 0) & (b != kInfSq);
    const std::int32_t lcx = lab_c[i].x;
    const std::int32_t lcy = lab_c[i].y;
    const std::int32_t lnx = lab_n[i].x;
    const std::int32_t lny = lab_n[i].y;
    const bool adjacent = (static_cast<std::uint32_t>(lcx - lnx + 1) <= 2u) & (static_cast<std::uint32_t>(lcy - lny + 1) <= 2u);
    const std::int32_t cx = x0 + i;
    const auto ex = static_cast<std::uint32_t>(cx - lnx);
    const auto ey = static_cast<std::uint32_t>(yc - lny);
    const auto fx = static_cast<std::uint32_t>(cx + dx - lcx);
    const auto fy = static_cast<std::uint32_t>(yc + dy - lcy);
    const std::uint32_t stab_c = ex * ex + ey * ey - static_cast<std::uint32_t>(a);
    const std::uint32_t stab_n = fx * fx + fy * fy - static_cast<std::uint32_t>(b);
    const bool base = valid & !adjacent;
    mark_c[i] = static_cast<std::uint8_t>(mark_c[i] | (base & (stab_c <= stab_n)));
    mark_n[i] = static_cast<std::uint8_t>(mark_n[i] | (base & (stab_n <= stab_c)));
  }
}

RTEB_ALWAYS_INLINE void OrMarksBody(std::uint8_t* __restrict mark, const std::uint8_t* __restrict other, int w) {
  for (int x = 0; x < w; ++x) mark[x] = static_cast<std::uint8_t>(mark[x] | other[x]);
}

RTEB_ALWAYS_INLINE void VoronoiSitesRowBody(const std::uint8_t* __restrict mark, std::uint8_t* __restrict flags,
                                            const std::int32_t* __restrict below, std::int32_t* __restrict col, int w,
                                            int y) {
  if (below != nullptr) {
    for (int x = 0; x < w; ++x) {
      flags[x] = mark[x] != 0 ? kSite : 0;
      col[x] = mark[x] != 0 ? y : below[x];
    }
  } else {
    for (int x = 0; x < w; ++x) {
      flags[x] = mark[x] != 0 ? kSite : 0;
      col[x] = mark[x] != 0 ? y : kNoRow;
    }
  }
}

void OrMarksGeneric(std::uint8_t* mark, const std::uint8_t* other, int w) { OrMarksBody(mark, other, w); }
void VoronoiSitesRowGeneric(const std::uint8_t* mark, std::uint8_t* flags, const std::int32_t* below,
                            std::int32_t* col, int w, int y) {
  VoronoiSitesRowBody(mark, flags, below, col, w, y);
}

void MarkObstacleRowGeneric(const CellState* cells, bool unknown_is_site, std::uint8_t* flags,
                            const std::int32_t* prev, std::int32_t* out, int w, int y) {
  MarkObstacleRowBody(cells, unknown_is_site, flags, prev, out, w, y);
}
void CombineColumnRowGeneric(const std::int32_t* stored, std::int32_t* running, const std::uint8_t* flags, int w,
                             int y, std::int32_t* nearest) {
  CombineColumnRowBody(stored, running, flags, w, y, nearest);
}
void VoronoiEdgesGeneric(const std::int32_t* sq_c, const Label* lab_c, const std::int32_t* sq_n, const Label* lab_n,
                         int count, int x0, int yc, int dx, int dy, std::uint8_t* mark_c, std::uint8_t* mark_n) {
  VoronoiEdgesBody(sq_c, lab_c, sq_n, lab_n, count, x0, yc, dx, dy, mark_c, mark_n);
}

#if RTEB_X86_DISPATCH
__attribute__((target("avx2"))) void OrMarksAvx2(std::uint8_t* mark, const std::uint8_t* other, int w) {
  OrMarksBody(mark, other, w);
}
__attribute__((target("avx2"))) void VoronoiSitesRowAvx2(const std::uint8_t* mark, std::uint8_t* flags,
                                                         const std::int32_t* below, std::int32_t* col, int w, int y) {
  VoronoiSitesRowBody(mark, flags, below, col, w, y);
}
__attribute__((target("avx2"))) void MarkObstacleRowAvx2(const CellState* cells, bool unknown_is_site,
                                                         std::uint8_t* flags, const std::int32_t* prev,
                                                         std::int32_t* out, int w, int y) {
  MarkObstacleRowBody(cells, unknown_is_site, flags, prev, out, w, y);
}
__attribute__((target("avx2"))) void CombineColumnRowAvx2(const std::int32_t* stored, std::int32_t* running,
                                                          const std::uint8_t* flags, int w, int y,
                                                          std::int32_t* nearest) {
  CombineColumnRowBody(stored, running, flags, w, y, nearest);
}
__attribute__((target("avx2"))) void VoronoiEdgesAvx2(const std::int32_t* sq_c, const Label* lab_c,
                                                      const std::int32_t* sq_n, const Label* lab_n, int count, int x0,
                                                      int yc, int dx, int dy, std::uint8_t* mark_c,
                                                      std::uint8_t* mark_n) {
  VoronoiEdgesBody(sq_c, lab_c, sq_n, lab_n, count, x0, yc, dx, dy, mark_c, mark_n);
}

// DistanceAndFieldRow with AVX2: table lookups by gather, the field in the same float operations
// as FieldOf; cells beyond the table are redone by the scalar code.
__attribute__((target("avx2"))) void DistanceAndFieldRowAvx2(const std::int32_t* sq_obs, const std::int32_t* sq_vor,
                                                             int w, const FieldParams& p, float* dist,
                                                             float* field) {
  const __m256i last = _mm256_set1_epi32(kSqrtTableSize - 1);
  const __m256i inf = _mm256_set1_epi32(kInfSq);
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256 zero = _mm256_setzero_ps();
  const __m256 d_max = _mm256_set1_ps(p.d_obs_max);
  const __m256 lambda = _mm256_set1_ps(p.lambda);
  __m256i beyond = _mm256_setzero_si256();
  int x = 0;
  for (; x + 8 <= w; x += 8) {
    const __m256i so = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(sq_obs + x));
    const __m256i sv = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(sq_vor + x));
    beyond = _mm256_or_si256(beyond, _mm256_or_si256(_mm256_cmpgt_epi32(so, last), _mm256_cmpgt_epi32(sv, last)));
    const __m256 d = _mm256_i32gather_ps(p.sqrt_table, _mm256_min_epi32(so, last), 4);
    const __m256 dv = _mm256_i32gather_ps(p.sqrt_table, _mm256_min_epi32(sv, last), 4);
    const __m256 has = _mm256_castsi256_ps(_mm256_xor_si256(_mm256_cmpeq_epi32(sv, inf), _mm256_set1_epi32(-1)));
    const __m256 q = _mm256_div_ps(d, d_max);
    const __m256 a = p.paper_falloff ? _mm256_sub_ps(one, _mm256_mul_ps(q, q))
                                     : _mm256_mul_ps(_mm256_sub_ps(one, q), _mm256_sub_ps(one, q));
    const __m256 num = _mm256_mul_ps(_mm256_mul_ps(a, lambda), _mm256_blendv_ps(one, dv, has));
    const __m256 den = _mm256_mul_ps(_mm256_add_ps(lambda, d), _mm256_blendv_ps(one, _mm256_add_ps(d, dv), has));
    __m256 f = _mm256_div_ps(num, den);
    f = _mm256_blendv_ps(f, one, _mm256_cmp_ps(d, zero, _CMP_LE_OQ));
    f = _mm256_blendv_ps(zero, f, _mm256_cmp_ps(d, d_max, _CMP_LT_OQ));
    _mm256_storeu_ps(dist + x, d);
    _mm256_storeu_ps(field + x, f);
  }
  for (; x < w; ++x) {
    dist[x] = MetresOf(sq_obs[x], p);
    field[x] = FieldOf(dist[x], sq_vor[x], p);
  }
  if (!_mm256_testz_si256(beyond, beyond)) {
    for (x = 0; x < w; ++x) {
      if (sq_obs[x] > kSqrtTableSize - 1 || sq_vor[x] > kSqrtTableSize - 1) {
        dist[x] = MetresOf(sq_obs[x], p);
        field[x] = FieldOf(dist[x], sq_vor[x], p);
      }
    }
  }
}
#endif

}  // namespace

void FillSqrtTable(double resolution, std::vector<float>* table) {
  table->resize(kSqrtTableSize);
  for (std::int32_t i = 0; i < kSqrtTableSize; ++i)
    (*table)[i] = static_cast<float>(std::sqrt(static_cast<double>(i)) * resolution);
}

float MetresOf(std::int32_t sq, const FieldParams& p) {
  if (sq < kSqrtTableSize) return p.sqrt_table[sq];
  if (sq == kInfSq) return std::numeric_limits<float>::infinity();
  return static_cast<float>(std::sqrt(static_cast<double>(sq)) * p.resolution);
}

float FieldOf(float d, std::int32_t vor_sq, const FieldParams& p) {
  if (!(d < p.d_obs_max)) return 0.0f;
  if (d <= 0.0f) return 1.0f;
  const float q = d / p.d_obs_max;
  const float a = p.paper_falloff ? 1.0f - q * q : (1.0f - q) * (1.0f - q);
  const bool has = vor_sq != kInfSq;
  const float dv = has ? MetresOf(vor_sq, p) : 1.0f;
  const float num = (a * p.lambda) * dv;
  const float den = (p.lambda + d) * (has ? d + dv : 1.0f);
  return num / den;
}

void OrMarks(std::uint8_t* mark, const std::uint8_t* other, int w) {
#if RTEB_X86_DISPATCH
  if (HasAvx2()) return OrMarksAvx2(mark, other, w);
#endif
  OrMarksGeneric(mark, other, w);
}

void VoronoiSitesRow(const std::uint8_t* mark, std::uint8_t* flags, const std::int32_t* below, std::int32_t* col,
                     int w, int y) {
#if RTEB_X86_DISPATCH
  if (HasAvx2()) return VoronoiSitesRowAvx2(mark, flags, below, col, w, y);
#endif
  VoronoiSitesRowGeneric(mark, flags, below, col, w, y);
}

void MarkObstacleRow(const CellState* cells, bool unknown_is_site, std::uint8_t* flags, const std::int32_t* prev,
                     std::int32_t* out, int w, int y) {
#if RTEB_X86_DISPATCH
  if (HasAvx2()) return MarkObstacleRowAvx2(cells, unknown_is_site, flags, prev, out, w, y);
#endif
  MarkObstacleRowGeneric(cells, unknown_is_site, flags, prev, out, w, y);
}

void CombineColumnRow(const std::int32_t* stored, std::int32_t* running, const std::uint8_t* flags, int w, int y,
                      std::int32_t* nearest) {
#if RTEB_X86_DISPATCH
  if (HasAvx2()) return CombineColumnRowAvx2(stored, running, flags, w, y, nearest);
#endif
  CombineColumnRowGeneric(stored, running, flags, w, y, nearest);
}

void VoronoiEdges(const std::int32_t* sq_c, const Label* lab_c, const std::int32_t* sq_n, const Label* lab_n,
                  int count, int x0, int yc, int dx, int dy, std::uint8_t* mark_c, std::uint8_t* mark_n) {
#if RTEB_X86_DISPATCH
  if (HasAvx2()) return VoronoiEdgesAvx2(sq_c, lab_c, sq_n, lab_n, count, x0, yc, dx, dy, mark_c, mark_n);
#endif
  VoronoiEdgesGeneric(sq_c, lab_c, sq_n, lab_n, count, x0, yc, dx, dy, mark_c, mark_n);
}

void DistanceAndFieldRow(const std::int32_t* sq_obs, const std::int32_t* sq_vor, int w, const FieldParams& p,
                         float* dist, float* field) {
#if RTEB_X86_DISPATCH
  if (HasAvx2()) return DistanceAndFieldRowAvx2(sq_obs, sq_vor, w, p, dist, field);
#endif
  for (int x = 0; x < w; ++x) {
    dist[x] = MetresOf(sq_obs[x], p);
    field[x] = FieldOf(dist[x], sq_vor[x], p);
  }
}

}  // namespace voronoi_internal
}  // namespace rteb
