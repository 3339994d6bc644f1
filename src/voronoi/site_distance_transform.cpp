#include "site_distance_transform.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#if RTEB_X86_DISPATCH
#include <immintrin.h>
#endif

namespace rteb {
namespace voronoi_internal {
namespace {

constexpr Label kNone{kNoLabel, kNoLabel};
constexpr int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};

inline std::int64_t Sq(std::int64_t v) { return v * v; }

// Ties between equally near sites go to the smallest (x, then y), in the full transform (by the
// order of its sweeps) and in the wavefront alike, so that both give the same labels.
inline bool Better(std::int64_t d, Label l, std::int32_t cur_d, Label cur_l) {
  return d < cur_d || (d == cur_d && (l.x < cur_l.x || (l.x == cur_l.x && l.y < cur_l.y)));
}

// The windowed row pass (SolveRowWindowed) packs a candidate column u = x + k of cell x into one
// int32 key, (x - u)^2 + g(u)^2 in the high bits and k + kKeyOffset in the low kKeyShift bits, so
// that the minimum key is the nearest candidate with ties to the smallest column.
constexpr int kKeyShift = 6;
constexpr std::int32_t kKeyOffset = 32;
constexpr std::int32_t kKeyLowMask = (1 << kKeyShift) - 1;
constexpr int kMaxWin = 31;  // largest |k| tried (k + kKeyOffset must fit in the low bits)
constexpr int kChunk = 16;   // cells solved together; each chunk widens its window until exact
// Vertical distances are clamped to kGClamp in the keys: a clamped candidate costs at least
// kGClamp^2 > (kMaxWin + 1)^2, more than any value the window can certify, so it never wins.
constexpr std::int32_t kGClamp = 64;
constexpr std::int32_t kKeyFar = (kGClamp * kGClamp) << kKeyShift;
constexpr int kKeyPadLeft = kMaxWin + 1;  // key_row_[u + kKeyPadLeft] holds column u

}  // namespace

void SiteDistanceTransform::InitRing() {
  const int width = width_;
  const int height = height_;
  auto ring = [&](int x, int y) {
    const std::size_t p = Pad(x, y);
    // Ring cells hold distance 0 so that the wavefront never writes them.
    sqdist_[p] = 0;
    flags_[p] = static_cast<std::uint8_t>(kRing | (ring_sites_ ? kSite : 0));
    label_[p] = ring_sites_ ? Label{static_cast<std::int16_t>(x), static_cast<std::int16_t>(y)} : kNone;
  };
  for (int x = -1; x <= width; ++x) {
    ring(x, -1);
    ring(x, height);
  }
  for (int y = 0; y < height; ++y) {
    ring(-1, y);
    ring(width, y);
  }
  for (int k = 0; k < 8; ++k) offsets_[k] = kDy[k] * stride_ + kDx[k];
  // Key row: the inner columns are written per row; the wall columns -1 and width are sites of
  // the row itself (g = 0) when the ring is a wall; everything beyond never wins.
  key_row_.assign(static_cast<std::size_t>(kKeyPadLeft + width + kChunk + kMaxWin + 1), kKeyFar);
  const std::int32_t wall_key = ring_sites_ ? 0 : kKeyFar;
  key_row_[kKeyPadLeft - 1] = wall_key;
  key_row_[static_cast<std::size_t>(kKeyPadLeft + width)] = wall_key;
  // Changes not yet propagated are dropped (the caller rebuilds from its own sites).
  heap_.clear();
  pending_.clear();
  raise_stack_.clear();
  pass_stack_.clear();
  raised_.clear();
  border_.clear();
}

std::size_t SiteDistanceTransform::SetShape(int width, int height, bool ring_sites, std::int64_t max_sqdist) {
  width_ = width;
  height_ = height;
  stride_ = width + 2;
  ring_sites_ = ring_sites;
  max_sqdist_ = std::min<std::int64_t>(max_sqdist, kInfSq - 1);
  return static_cast<std::size_t>(width + 2) * static_cast<std::size_t>(height + 2);
}

void SiteDistanceTransform::Reset(int width, int height, bool ring_sites, std::int64_t max_sqdist) {
  const std::size_t n = SetShape(width, height, ring_sites, max_sqdist);
  sqdist_.assign(n, kInfSq);
  label_.assign(n, kNone);
  flags_.assign(n, 0);
  InitRing();
}

void SiteDistanceTransform::PrepareFullBuild(int width, int height, bool ring_sites, std::int64_t max_sqdist) {
  const std::size_t n = SetShape(width, height, ring_sites, max_sqdist);
  // resize() keeps the old contents: every inner cell is overwritten by the full build.
  sqdist_.resize(n);
  label_.resize(n);
  flags_.resize(n);
  InitRing();
}

void SiteDistanceTransform::FullBuild() {
  const int w = width_;
  const int h = height_;
  heap_.clear();
  pending_.clear();
  column_site_row_.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  column_below_.assign(static_cast<std::size_t>(w), ColumnInitBelow());
  row_nearest_.resize(static_cast<std::size_t>(w));
  std::int32_t* col = column_site_row_.data();
  std::int32_t* below = column_below_.data();
  std::int32_t* nearest = row_nearest_.data();

  // Column pass, downwards: the nearest site row at or above each cell.
  const std::int32_t above_init = ColumnInitAbove();
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* f = &flags_[Pad(0, y)];
    std::int32_t* row = col + static_cast<std::size_t>(y) * w;
    if (y > 0) {
      const std::int32_t* prev = row - w;
      for (int x = 0; x < w; ++x) row[x] = (f[x] & kSite) ? y : prev[x];
    } else {
      for (int x = 0; x < w; ++x) row[x] = (f[x] & kSite) ? y : above_init;
    }
  }
  // Upwards: combine with the nearest site row strictly below (ties to the smaller row), then
  // the row pass.
  for (int y = h - 1; y >= 0; --y) {
    const std::uint8_t* f = &flags_[Pad(0, y)];
    const std::int32_t* row = col + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const std::int32_t a = row[x];
      const std::int32_t b = below[x];
      nearest[x] = std::abs(a - y) <= std::abs(b - y) ? a : b;
      below[x] = (f[x] & kSite) ? y : b;
    }
    SolveRow(y, nearest);
  }
}

void SiteDistanceTransform::SolveRow(int y, const std::int32_t* nearest_row) {
  if (!SolveRowWindowed(y, nearest_row)) SolveRowEnvelope(y, nearest_row);
}

namespace {

// Writes the n cells of the chunk at x0 from their packed keys (squared distance in the high
// bits, column offset in the low bits): the squared distance and the nearest site's label, or
// "none" beyond max_sq. Shared by the portable and the AVX2 row kernels.
inline __attribute__((always_inline)) void UnpackChunk(const std::int32_t* best, int n, int x0, int y, int w,
                                                       std::int32_t max_sq, const std::int32_t* nearest_row,
                                                       std::int32_t* out_d, Label* out_l) {
  for (int i = 0; i < n; ++i) {
    const int x = x0 + i;
    const std::int32_t key = best[i];
    const std::int32_t d = key >> kKeyShift;
    const std::int32_t u = x + (key & kKeyLowMask) - kKeyOffset;
    if (d <= max_sq) {
      out_d[x] = d;
      const std::int32_t ly = (u < 0 || u >= w) ? y : nearest_row[u];
      out_l[x] = Label{static_cast<std::int16_t>(u), static_cast<std::int16_t>(ly)};
    } else {
      out_d[x] = kInfSq;
      out_l[x] = kNone;
    }
  }
}

// d^2(x) = min_u (x - u)^2 + g(u)^2 over the columns u, g(u) = |nearest_row[u] - y|. Each chunk of
// kChunk cells takes the minimum key over the columns x - k .. x + k for k = 0, 1, 2, ... (plain
// int32 min over arrays: vectorised, no data-dependent branch per cell) until every cell of the
// chunk has a value below (k + 1)^2 — then no column farther than k can reach it, and the result
// is exact with ties to the smallest column. Returns false (row not written) when some chunk
// needs a window wider than kMaxWin; the caller then uses the envelope. `keys` points at column
// 0 of the padded key row (see InitRing).
inline __attribute__((always_inline)) bool WindowRowBody(std::int32_t* keys, const std::int32_t* nearest_row, int w,
                                                         int y, std::int32_t max_sq, std::int32_t* out_d,
                                                         Label* out_l) {
  for (int x = 0; x < w; ++x) {
    std::int32_t g = nearest_row[x] - y;
    g = g < 0 ? -g : g;
    g = g < kGClamp ? g : kGClamp;
    keys[x] = (g * g) << kKeyShift;
  }
  for (int x0 = 0; x0 < w; x0 += kChunk) {
    const std::int32_t* kc = keys + x0;
    const int n = std::min(kChunk, w - x0);
    std::int32_t best[kChunk];
    for (int i = 0; i < kChunk; ++i) best[i] = kc[i] + kKeyOffset;
    for (int i = n; i < kChunk; ++i) best[i] = 0;  // past the row's end: never blocks the exit
    for (int k = 0;;) {
      std::int32_t worst = 0;
      for (int i = 0; i < kChunk; ++i) worst = std::max(worst, best[i]);
      if (worst < (((k + 1) * (k + 1)) << kKeyShift)) break;
      if (++k > kMaxWin) return false;
      const std::int32_t base = (k * k) << kKeyShift;
      const std::int32_t left = base + kKeyOffset - k;
      const std::int32_t right = base + kKeyOffset + k;
      const std::int32_t* kl = kc - k;
      const std::int32_t* kr = kc + k;
      for (int i = 0; i < kChunk; ++i) best[i] = std::min(best[i], kl[i] + left);
      for (int i = 0; i < kChunk; ++i) best[i] = std::min(best[i], kr[i] + right);
    }
    UnpackChunk(best, n, x0, y, w, max_sq, nearest_row, out_d, out_l);
  }
  return true;
}

bool WindowRowGeneric(std::int32_t* keys, const std::int32_t* nearest_row, int w, int y, std::int32_t max_sq,
                      std::int32_t* out_d, Label* out_l) {
  return WindowRowBody(keys, nearest_row, w, y, max_sq, out_d, out_l);
}

#if RTEB_X86_DISPATCH
// WindowRowBody with AVX2 intrinsics: a chunk is two vectors of 8 keys.
static_assert(kChunk == 16, "the AVX2 window kernel holds a chunk in two vectors");
__attribute__((target("avx2"))) bool WindowRowAvx2(std::int32_t* keys, const std::int32_t* nearest_row, int w, int y,
                                                   std::int32_t max_sq, std::int32_t* out_d, Label* out_l) {
  for (int x = 0; x < w; ++x) {
    std::int32_t g = nearest_row[x] - y;
    g = g < 0 ? -g : g;
    g = g < kGClamp ? g : kGClamp;
    keys[x] = (g * g) << kKeyShift;
  }
  const __m256i offset = _mm256_set1_epi32(kKeyOffset);
  const __m256i lanes_lo = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i lanes_hi = _mm256_setr_epi32(8, 9, 10, 11, 12, 13, 14, 15);
  const __m256i low_mask = _mm256_set1_epi32(kKeyLowMask);
  const __m256i minus_one = _mm256_set1_epi32(-1);
  const __m256i width = _mm256_set1_epi32(w);
  const __m256i row_y = _mm256_set1_epi32(y);
  const __m256i low16 = _mm256_set1_epi32(0xFFFF);
  const __m256i max_sq_v = _mm256_set1_epi32(max_sq);
  const __m256i inf = _mm256_set1_epi32(kInfSq);
  // A Label is {x, y} in 16 bits each: x in the low half of the little-endian 32-bit word.
  static_assert(sizeof(Label) == 4, "labels are stored as one 32-bit word");
  const __m256i none = _mm256_set1_epi32(static_cast<std::int32_t>(0x80008000u));
  alignas(32) std::int32_t best[kChunk];
  for (int x0 = 0; x0 < w; x0 += kChunk) {
    const std::int32_t* kc = keys + x0;
    __m256i b0 = _mm256_add_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(kc)), offset);
    __m256i b1 = _mm256_add_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(kc + 8)), offset);
    const int n = std::min(kChunk, w - x0);
    if (n < kChunk) {  // past the row's end: 0, which never blocks the exit
      const __m256i nv = _mm256_set1_epi32(n);
      b0 = _mm256_and_si256(b0, _mm256_cmpgt_epi32(nv, lanes_lo));
      b1 = _mm256_and_si256(b1, _mm256_cmpgt_epi32(nv, lanes_hi));
    }
    for (int k = 0;;) {
      // Done when every key is below (k + 1)^2 << kKeyShift.
      const __m256i limit = _mm256_set1_epi32((((k + 1) * (k + 1)) << kKeyShift) - 1);
      const __m256i over = _mm256_or_si256(_mm256_cmpgt_epi32(b0, limit), _mm256_cmpgt_epi32(b1, limit));
      if (_mm256_testz_si256(over, over)) break;
      if (++k > kMaxWin) return false;
      const std::int32_t base = (k * k) << kKeyShift;
      const __m256i left = _mm256_set1_epi32(base + kKeyOffset - k);
      const __m256i right = _mm256_set1_epi32(base + kKeyOffset + k);
      const std::int32_t* kl = kc - k;
      const std::int32_t* kr = kc + k;
      b0 = _mm256_min_epi32(b0, _mm256_add_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(kl)), left));
      b1 = _mm256_min_epi32(b1, _mm256_add_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(kl + 8)), left));
      b0 = _mm256_min_epi32(b0, _mm256_add_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(kr)), right));
      b1 = _mm256_min_epi32(b1, _mm256_add_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(kr + 8)), right));
    }
    if (n == kChunk) {
      // Distance = key >> kKeyShift, column u = x + low bits - kKeyOffset, label row from the
      // column pass (gathered; the row itself for the wall columns), capped cells to none.
      const __m256i b[2] = {b0, b1};
      for (int half = 0; half < 2; ++half) {
        const int xh = x0 + 8 * half;
        const __m256i d = _mm256_srai_epi32(b[half], kKeyShift);
        const __m256i u = _mm256_add_epi32(_mm256_add_epi32(_mm256_set1_epi32(xh - kKeyOffset), lanes_lo),
                                           _mm256_and_si256(b[half], low_mask));
        const __m256i inside = _mm256_and_si256(_mm256_cmpgt_epi32(u, minus_one), _mm256_cmpgt_epi32(width, u));
        const __m256i ly = _mm256_mask_i32gather_epi32(row_y, nearest_row, u, inside, 4);
        const __m256i label = _mm256_or_si256(_mm256_and_si256(u, low16), _mm256_slli_epi32(ly, 16));
        const __m256i capped = _mm256_cmpgt_epi32(d, max_sq_v);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(out_d + xh), _mm256_blendv_epi8(d, inf, capped));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(out_l + xh), _mm256_blendv_epi8(label, none, capped));
      }
      continue;
    }
    _mm256_store_si256(reinterpret_cast<__m256i*>(best), b0);
    _mm256_store_si256(reinterpret_cast<__m256i*>(best + 8), b1);
    UnpackChunk(best, n, x0, y, w, max_sq, nearest_row, out_d, out_l);
  }
  return true;
}
#endif

}  // namespace

bool SiteDistanceTransform::SolveRowWindowed(int y, const std::int32_t* nearest_row) {
  std::int32_t* keys = key_row_.data() + kKeyPadLeft;
  std::int32_t* out_d = &sqdist_[Pad(0, y)];
  Label* out_l = &label_[Pad(0, y)];
  const auto max_sq = static_cast<std::int32_t>(max_sqdist_);
#if RTEB_X86_DISPATCH
  if (HasAvx2()) return WindowRowAvx2(keys, nearest_row, width_, y, max_sq, out_d, out_l);
#endif
  return WindowRowGeneric(keys, nearest_row, width_, y, max_sq, out_d, out_l);
}

// The lower envelope of the parabolas (Meijster, Roerdink and Hesselink 2000), linear per row,
// for rows whose nearest sites are too far for the window.
void SiteDistanceTransform::SolveRowEnvelope(int y, const std::int32_t* nearest_row) {
  const int w = width_;
  env_site_.resize(static_cast<std::size_t>(w) + 2);
  env_start_.resize(static_cast<std::size_t>(w) + 2);
  env_g2_.resize(static_cast<std::size_t>(w) + 2);
  std::int32_t* s = env_site_.data();
  std::int32_t* t = env_start_.data();
  std::int64_t* g2 = env_g2_.data();
  std::int32_t* out_d = &sqdist_[Pad(0, y)];
  Label* out_l = &label_[Pad(0, y)];
  int q = -1;
  auto add = [&](std::int32_t u, std::int64_t gu2) {
    while (q >= 0 && Sq(t[q] - s[q]) + g2[q] > Sq(t[q] - u) + gu2) --q;
    if (q < 0) {
      q = 0;
      s[0] = u;
      t[0] = 0;
      g2[0] = gu2;
      return;
    }
    // First x at which u is strictly closer than s[q]: floor(sep) + 1. The numerator is an
    // exact integer in double, so the floor of the correctly rounded quotient is exact.
    const std::int64_t num = Sq(u) - Sq(s[q]) + gu2 - g2[q];
    const double sep = static_cast<double>(num) / (2.0 * static_cast<double>(u - s[q]));
    std::int64_t fl = static_cast<std::int64_t>(sep);
    if (static_cast<double>(fl) > sep) --fl;
    const std::int64_t start = fl + 1;
    if (start < w) {
      ++q;
      s[q] = u;
      t[q] = static_cast<std::int32_t>(start);
      g2[q] = gu2;
    }
  };
  if (ring_sites_) add(-1, 0);
  for (int u = 0; u < w; ++u) {
    const std::int32_t r = nearest_row[u];
    if (r != kNoRow) add(u, Sq(r - y));
  }
  if (ring_sites_) add(w, 0);
  if (q < 0) {
    std::fill(out_d, out_d + w, kInfSq);
    std::fill(out_l, out_l + w, kNone);
    return;
  }
  for (int x = w - 1; x >= 0; --x) {
    const std::int32_t u = s[q];
    const std::int64_t d = Sq(x - u) + g2[q];
    if (d <= max_sqdist_) {
      out_d[x] = static_cast<std::int32_t>(d);
      const std::int32_t ly = (u < 0 || u >= w) ? y : nearest_row[u];
      out_l[x] = Label{static_cast<std::int16_t>(u), static_cast<std::int16_t>(ly)};
    } else {
      out_d[x] = kInfSq;
      out_l[x] = kNone;
    }
    if (x == t[q]) --q;
  }
}

// A 4-ary min-heap on the key (shallower than a binary one: fewer moves per push and pop).
void SiteDistanceTransform::Push(std::int32_t key, std::uint32_t p, Label site) {
  std::size_t i = heap_.size();
  const Entry e{key, p, site};
  heap_.push_back(e);
  Entry* h = heap_.data();
  while (i > 0) {
    const std::size_t parent = (i - 1) >> 2;
    if (h[parent].key <= key) break;
    h[i] = h[parent];
    i = parent;
  }
  h[i] = e;
}

SiteDistanceTransform::Entry SiteDistanceTransform::Pop() {
  Entry* h = heap_.data();
  const Entry top = h[0];
  const Entry last = heap_.back();
  heap_.pop_back();
  const std::size_t n = heap_.size();
  if (n == 0) return top;
  std::size_t i = 0;
  for (;;) {
    const std::size_t c = 4 * i + 1;
    if (c >= n) break;
    std::size_t best = c;
    std::int32_t best_key = h[c].key;
    const std::size_t end = std::min(c + 4, n);
    for (std::size_t j = c + 1; j < end; ++j) {
      if (h[j].key < best_key) {
        best_key = h[j].key;
        best = j;
      }
    }
    if (best_key >= last.key) break;
    h[i] = h[best];
    i = best;
  }
  h[i] = last;
  return top;
}

void SiteDistanceTransform::AddSite(int x, int y) {
  const auto p = static_cast<std::uint32_t>(Pad(x, y));
  if (flags_[p] & kSite) return;
  // The cell keeps its old distance and label until the raise phase of Propagate is done.
  flags_[p] = static_cast<std::uint8_t>(flags_[p] | kSite | kFresh);
  Push(0, p, Label{static_cast<std::int16_t>(x), static_cast<std::int16_t>(y)});
  pending_.push_back(p);
}

void SiteDistanceTransform::RemoveSite(int x, int y) {
  const auto p = static_cast<std::uint32_t>(Pad(x, y));
  if (!(flags_[p] & kSite)) return;
  flags_[p] = static_cast<std::uint8_t>(flags_[p] & ~(kSite | kFresh));
  if (!(flags_[p] & kRaise) && label_[p].x == x && label_[p].y == y) {
    // Raised by Propagate (its label, itself, is kept until then).
    flags_[p] = static_cast<std::uint8_t>(flags_[p] | kRaise);
    raise_stack_.push_back(RaiseEntry{p, label_[p], false});
  }
  pending_.push_back(p);
}

// Exactness. Offering each cell's label to its 8 neighbours alone is not exact: a cell c whose
// nearest site is s can have its neighbours towards s all nearer to other sites (the lattice
// points of s's convex Voronoi region need not be 8-connected), so s never reaches c. But the
// digital straight segment from s to c (one cell per step of the major axis, the minor
// coordinate rounded) is an 8-connected path of cells each within half a cell, along the minor
// axis, of the real segment — whose points other than c lie in the interior of s's (convex)
// Voronoi region. So s is carried along every such path if each cell of it that rejects s (it has
// a better site o) passes s on to its neighbours farther from s, provided the cell could be on
// such a path: some point less than half a cell from it along the minor axis is strictly closer
// to s than to o. With f(q) = |q - s|^2 - |q - o|^2, which is affine, that is
// f(n) < |(o - s)_minor| (MayPassThrough). Strict: in front of a straight wall the neighbouring
// wall cells' regions end exactly half a cell away, and must not pass through every cell there.
// The test holds for o = any site, so it may be checked with whatever label the cell has at the
// time. Passing on only to farther cells makes the paths finite; each (cell, site) pair passes
// once.
//
// The slack |(o - s)_minor| for the cell at offset (ax, ay) from s: a cell of a digital segment
// other than on an exact diagonal has the segment's major axis as its own (|minor offset| <=
// |major offset|, rounded); on a diagonal either axis may be the minor one.
inline std::int64_t PassSlack(std::int64_t ax, std::int64_t ay, Label l, Label s) {
  const std::int64_t sx = std::abs(l.x - s.x);
  const std::int64_t sy = std::abs(l.y - s.y);
  ax = std::abs(ax);
  ay = std::abs(ay);
  return ax > ay ? sy : (ay > ax ? sx : std::max(sx, sy));
}

bool SiteDistanceTransform::MayPassThrough(std::uint32_t n, std::int64_t ax, std::int64_t ay, Label o,
                                           std::int64_t d) const {
  const Label l = label_[n];
  if (l.x == kNoLabel) return false;  // beyond the cap: so is every farther cell of the path
  return d - sqdist_[n] < PassSlack(ax, ay, l, o);
}

// Fibonacci hashing: the top bits of key * 2^64 / golden ratio (they depend on all of the key).
inline std::size_t PassSlot(std::uint64_t key, int shift) {
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift);
}

bool SiteDistanceTransform::FirstPassThrough(std::uint32_t n, Label o) {
  if (passed_.empty()) {
    passed_.assign(std::size_t{1} << 12, kEmptySlot);
    passed_shift_ = 64 - 12;
  }
  if (2 * (passed_used_.size() + 1) > passed_.size()) {
    // Grow: rehash the used slots into a table twice the size.
    std::vector<std::uint64_t> old;
    old.reserve(passed_used_.size());
    for (std::uint32_t i : passed_used_) old.push_back(passed_[i]);
    passed_.assign(2 * passed_.size(), kEmptySlot);
    --passed_shift_;
    passed_used_.clear();
    const std::size_t mask = passed_.size() - 1;
    for (std::uint64_t k : old) {
      std::size_t i = PassSlot(k, passed_shift_);
      while (passed_[i] != kEmptySlot) i = (i + 1) & mask;
      passed_[i] = k;
      passed_used_.push_back(static_cast<std::uint32_t>(i));
    }
  }
  const std::uint64_t key = (static_cast<std::uint64_t>(n) << 32) |
                            (static_cast<std::uint64_t>(static_cast<std::uint16_t>(o.x)) << 16) |
                            static_cast<std::uint64_t>(static_cast<std::uint16_t>(o.y));
  const std::size_t mask = passed_.size() - 1;
  std::size_t i = PassSlot(key, passed_shift_);
  while (passed_[i] != kEmptySlot) {
    if (passed_[i] == key) return false;
    i = (i + 1) & mask;
  }
  passed_[i] = key;
  passed_used_.push_back(static_cast<std::uint32_t>(i));
  return true;
}

void SiteDistanceTransform::ClearPassThroughSet() {
  for (std::uint32_t i : passed_used_) passed_[i] = kEmptySlot;
  passed_used_.clear();
}

// Two phases. 1: every cell whose label is a removed site is raised, and its labelled neighbours
// queued to refill it. The cells labelled with a removed site r are those of r's Voronoi region,
// which (see above) need not be 8-connected: the raise follows r also through the cells that may
// lie on a digital segment from r into its region, tested as in the lower wave. Throughout this
// phase every cell keeps its previous (exact) distance and label — raised cells are only flagged,
// added sites not yet written — so that test is made against the previous state, in which r's
// region was defined. 2: the raised cells are cleared, the added sites written, and the lower
// wave runs in order of squared distance from the added sites, the raised region's border and
// the wall.
void SiteDistanceTransform::Propagate(std::vector<std::uint32_t>* changed) {
  for (std::uint32_t p : pending_) MarkChanged(p, changed);
  while (!raise_stack_.empty()) {
    const RaiseEntry e = raise_stack_.back();
    raise_stack_.pop_back();
    if (!e.pass) {
      if (flags_[e.p] & kSite) {  // removed and added again: nothing to raise
        flags_[e.p] = static_cast<std::uint8_t>(flags_[e.p] & ~kRaise);
        continue;
      }
      raised_.push_back(e.p);
    }
    RaiseScan(e.p, e.site, e.pass, changed);
  }
  ClearPassThroughSet();
  for (std::uint32_t p : raised_) {
    flags_[p] = static_cast<std::uint8_t>(flags_[p] & ~kRaise);
    sqdist_[p] = kInfSq;
    label_[p] = kNone;
  }
  const auto ustride = static_cast<std::uint32_t>(stride_);
  for (std::uint32_t p : pending_) {
    if (!(flags_[p] & kFresh)) continue;
    flags_[p] = static_cast<std::uint8_t>(flags_[p] & ~kFresh);
    sqdist_[p] = 0;
    label_[p] = Label{static_cast<std::int16_t>(p % ustride - 1), static_cast<std::int16_t>(p / ustride - 1)};
  }
  pending_.clear();
  // The raised cells next to the wall are offered the wall cells.
  if (ring_sites_) {
    for (std::uint32_t p : raised_) {
      const int px = static_cast<int>(p % ustride) - 1;
      const int py = static_cast<int>(p / ustride) - 1;
      if (sqdist_[p] == 0 || (px > 0 && py > 0 && px < width_ - 1 && py < height_ - 1)) continue;
      for (int k = 0; k < 8; ++k) {
        const auto n = static_cast<std::uint32_t>(static_cast<std::int64_t>(p) + offsets_[k]);
        if (!(flags_[n] & kRing)) continue;
        const Label ln = label_[n];
        Offer(p, px - ln.x, py - ln.y, ln, Sq(px - ln.x) + Sq(py - ln.y), changed);
      }
    }
  }
  // A border cell may lie on a digital segment into the raised region from a neighbour's site
  // without having that site itself: offer it its neighbours' sites (to pass them through).
  for (std::uint32_t b : border_) {
    flags_[b] = static_cast<std::uint8_t>(flags_[b] & ~kBorder);
    const Label lb = label_[b];
    if (!LabelIsSite(lb)) continue;
    const int bx = static_cast<int>(b % ustride) - 1;
    const int by = static_cast<int>(b / ustride) - 1;
    for (int k = 0; k < 8; ++k) {
      const auto m = static_cast<std::uint32_t>(static_cast<std::int64_t>(b) + offsets_[k]);
      const Label lm = label_[m];
      if ((lm.x == lb.x && lm.y == lb.y) || !LabelIsSite(lm)) continue;
      Offer(b, bx - lm.x, by - lm.y, lm, Sq(bx - lm.x) + Sq(by - lm.y), changed);
    }
  }
  raised_.clear();
  border_.clear();
  // Passing a site through a cell does not depend on the order (MayPassThrough holds for any
  // label the cell may have), so those entries go on a stack, drained after each heap entry.
  for (;;) {
    while (!pass_stack_.empty()) {
      const Entry e = pass_stack_.back();
      pass_stack_.pop_back();
      Lower(e.p, e.site, e.key, /*own=*/false, changed);
    }
    if (heap_.empty()) break;
    const Entry e = Pop();
    if (!LabelIsSite(e.site)) continue;  // queued before its site was removed
    const Label l = label_[e.p];
    const bool own = e.key == sqdist_[e.p] && e.site.x == l.x && e.site.y == l.y;
    Lower(e.p, e.site, e.key, own, changed);
  }
  ClearPassThroughSet();
}

// Whether the raise of the removed site r must pass through cell n (at squared distance d from
// r): n may lie on a digital segment from r into r's region, by MayPassThrough's test against
// n's label in the previous state (a site of the previous state, even if removed now).
bool SiteDistanceTransform::MayPassRaise(std::uint32_t n, std::int64_t ax, std::int64_t ay, Label r,
                                         std::int64_t d) const {
  return MayPassThrough(n, ax, ay, r, d);
}

// Raise work at p for the removed site r. Not `pass` (p was labelled r): every neighbour labelled
// with a removed site is raised, every other labelled one becomes a border cell. Then (and only
// this when `pass`) the raise of r passes on to the neighbours farther from r that may lie on a
// digital segment from r (raising those labelled with a removed site).
void SiteDistanceTransform::RaiseScan(std::uint32_t p, Label r, bool pass, std::vector<std::uint32_t>* changed) {
  const int px = static_cast<int>(p % static_cast<std::uint32_t>(stride_)) - 1;
  const int py = static_cast<int>(p / static_cast<std::uint32_t>(stride_)) - 1;
  const std::int64_t ox = px - r.x;
  const std::int64_t oy = py - r.y;
  const std::int64_t d_p = Sq(ox) + Sq(oy);
  for (int k = 0; k < 8; ++k) {
    const auto n = static_cast<std::uint32_t>(static_cast<std::int64_t>(p) + offsets_[k]);
    const std::uint8_t fn = flags_[n];
    if (fn & kRing) continue;
    const Label ln = label_[n];
    if (ln.x == kNoLabel) continue;  // beyond the cap
    const std::int64_t d = Sq(ox + kDx[k]) + Sq(oy + kDy[k]);
    const bool farther = d > d_p;
    if (pass && !farther) continue;
    if (!(fn & kRaise)) {
      if (!LabelIsSite(ln)) {
        flags_[n] = static_cast<std::uint8_t>(fn | kRaise);
        MarkChanged(n, changed);
        raise_stack_.push_back(RaiseEntry{n, ln, false});
      } else if (!pass && !(fn & kBorder)) {
        // Labels do not change during the raise phase: one entry per border cell suffices.
        flags_[n] = static_cast<std::uint8_t>(fn | kBorder);
        Push(sqdist_[n], n, ln);
        border_.push_back(n);
      }
    }
    // Labelled r itself: raised, and scanned in full, anyway.
    if (farther && !(ln.x == r.x && ln.y == r.y) && MayPassRaise(n, ox + kDx[k], oy + kDy[k], r, d) &&
        FirstPassThrough(n, r))
      raise_stack_.push_back(RaiseEntry{n, r, true});
  }
}

// Offers site o at squared distance d to the inner cell n: n takes it when it is
// better (then n propagates it when popped), else o is queued to pass through n when n may lie
// on a digital segment from o into o's region (see MayPassThrough).
inline void SiteDistanceTransform::Offer(std::uint32_t n, std::int64_t ax, std::int64_t ay, Label o, std::int64_t d,
                                         std::vector<std::uint32_t>* changed) {
  if (d > max_sqdist_) return;
  const std::int32_t cur = sqdist_[n];
  if (d < cur || (d == cur && (o.x < label_[n].x || (o.x == label_[n].x && o.y < label_[n].y)))) {
    sqdist_[n] = static_cast<std::int32_t>(d);
    label_[n] = o;
    Push(sqdist_[n], n, o);
    MarkChanged(n, changed);
    return;
  }
  if (MayPassThrough(n, ax, ay, o, d) && FirstPassThrough(n, o)) pass_stack_.push_back(Entry{static_cast<std::int32_t>(d), n, o});
}

// Propagates site o from cell p (at squared distance d_p from it). When o is p's own label
// (`own`), o is offered to all 8 neighbours; otherwise p passes o through, and only if p may lie
// on a digital segment from o, to the neighbours farther from o.
void SiteDistanceTransform::Lower(std::uint32_t p, Label o, std::int64_t d_p, bool own,
                                  std::vector<std::uint32_t>* changed) {
  const int px = static_cast<int>(p % static_cast<std::uint32_t>(stride_)) - 1;
  const int py = static_cast<int>(p / static_cast<std::uint32_t>(stride_)) - 1;
  // p's offset from its site; |offset| <= 32001 per axis, so squares and sums fit in int64.
  const std::int64_t ox = px - o.x;
  const std::int64_t oy = py - o.y;
  if (!own && !MayPassThrough(p, ox, oy, o, d_p)) return;
  for (int k = 0; k < 8; ++k) {
    const auto n = static_cast<std::uint32_t>(static_cast<std::int64_t>(p) + offsets_[k]);
    if (flags_[n] & (kRing | kRaise)) continue;
    const std::int64_t d = Sq(ox + kDx[k]) + Sq(oy + kDy[k]);
    if (!own && d <= d_p) continue;
    // The common cases: n has o already, or o is no better and too far for MayPassThrough (its
    // slack is |l - o|_inf <= |l - n|_inf + |n - o|_inf for n's label l, so slack^2 <=
    // 2 (sqdist(n) + d)).
    const std::int64_t cur = sqdist_[n];
    const std::int64_t excess = d - cur;
    if (excess >= 0) {
      if (excess * excess >= 2 * (cur + d)) continue;
      const Label l = label_[n];
      if (l.x == o.x && l.y == o.y) continue;
    }
    Offer(n, ox + kDx[k], oy + kDy[k], o, d, changed);
  }
}

}  // namespace voronoi_internal
}  // namespace rteb
