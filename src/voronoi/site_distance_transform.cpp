#include "site_distance_transform.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#if RTEB_VORONOI_X86_DISPATCH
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
  heap_.clear();
  pending_.clear();
}

void SiteDistanceTransform::Reset(int width, int height, bool ring_sites, std::int64_t max_sqdist) {
  width_ = width;
  height_ = height;
  stride_ = width + 2;
  ring_sites_ = ring_sites;
  max_sqdist_ = std::min<std::int64_t>(max_sqdist, kInfSq - 1);
  const std::size_t n = static_cast<std::size_t>(width + 2) * static_cast<std::size_t>(height + 2);
  sqdist_.assign(n, kInfSq);
  label_.assign(n, kNone);
  flags_.assign(n, 0);
  InitRing();
}

void SiteDistanceTransform::PrepareFullBuild(int width, int height, bool ring_sites, std::int64_t max_sqdist) {
  width_ = width;
  height_ = height;
  stride_ = width + 2;
  ring_sites_ = ring_sites;
  max_sqdist_ = std::min<std::int64_t>(max_sqdist, kInfSq - 1);
  const std::size_t n = static_cast<std::size_t>(width + 2) * static_cast<std::size_t>(height + 2);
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
  return true;
}

bool WindowRowGeneric(std::int32_t* keys, const std::int32_t* nearest_row, int w, int y, std::int32_t max_sq,
                      std::int32_t* out_d, Label* out_l) {
  return WindowRowBody(keys, nearest_row, w, y, max_sq, out_d, out_l);
}

#if RTEB_VORONOI_X86_DISPATCH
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
  return true;
}
#endif

}  // namespace

bool SiteDistanceTransform::SolveRowWindowed(int y, const std::int32_t* nearest_row) {
  std::int32_t* keys = key_row_.data() + kKeyPadLeft;
  std::int32_t* out_d = &sqdist_[Pad(0, y)];
  Label* out_l = &label_[Pad(0, y)];
  const auto max_sq = static_cast<std::int32_t>(max_sqdist_);
#if RTEB_VORONOI_X86_DISPATCH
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
void SiteDistanceTransform::Push(std::int32_t key, std::uint32_t p) {
  std::size_t i = heap_.size();
  heap_.push_back(Entry{key, p});
  Entry* h = heap_.data();
  while (i > 0) {
    const std::size_t parent = (i - 1) >> 2;
    if (h[parent].key <= key) break;
    h[i] = h[parent];
    i = parent;
  }
  h[i] = Entry{key, p};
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
  flags_[p] = static_cast<std::uint8_t>((flags_[p] | kSite) & ~kRaise);
  sqdist_[p] = 0;
  label_[p] = Label{static_cast<std::int16_t>(x), static_cast<std::int16_t>(y)};
  Push(0, p);
  pending_.push_back(p);
}

void SiteDistanceTransform::RemoveSite(int x, int y) {
  const auto p = static_cast<std::uint32_t>(Pad(x, y));
  if (!(flags_[p] & kSite)) return;
  flags_[p] = static_cast<std::uint8_t>((flags_[p] & ~kSite) | kRaise);
  sqdist_[p] = kInfSq;
  label_[p] = kNone;
  Push(0, p);
  pending_.push_back(p);
}

void SiteDistanceTransform::Propagate(std::vector<std::uint32_t>* changed) {
  for (std::uint32_t p : pending_) MarkChanged(p, changed);
  pending_.clear();
  while (!heap_.empty()) {
    const Entry e = Pop();
    if (flags_[e.p] & kRaise) {
      Raise(e.p, changed);
    } else if (e.key == sqdist_[e.p] && LabelIsSite(label_[e.p])) {
      Lower(e.p, changed);
    }
  }
}

void SiteDistanceTransform::Raise(std::uint32_t p, std::vector<std::uint32_t>* changed) {
  flags_[p] = static_cast<std::uint8_t>(flags_[p] & ~kRaise);
  const int px = static_cast<int>(p % static_cast<std::uint32_t>(stride_)) - 1;
  const int py = static_cast<int>(p / static_cast<std::uint32_t>(stride_)) - 1;
  for (int k = 0; k < 8; ++k) {
    const auto n = static_cast<std::uint32_t>(static_cast<std::int64_t>(p) + offsets_[k]);
    const std::uint8_t fn = flags_[n];
    if (fn & kRaise) continue;
    const Label ln = label_[n];
    if (ln.x == kNoLabel) continue;
    if (fn & kRing) {
      // A wall cell: it is its own nearest site; offer it to p directly.
      const std::int64_t d = Sq(px - ln.x) + Sq(py - ln.y);
      if (Better(d, ln, sqdist_[p], label_[p]) && d <= max_sqdist_) {
        sqdist_[p] = static_cast<std::int32_t>(d);
        label_[p] = ln;
        Push(sqdist_[p], p);
        MarkChanged(p, changed);
      }
      continue;
    }
    Push(sqdist_[n], n);
    if (!LabelIsSite(ln)) {
      sqdist_[n] = kInfSq;
      label_[n] = kNone;
      flags_[n] = static_cast<std::uint8_t>(fn | kRaise);
      MarkChanged(n, changed);
    }
  }
}

void SiteDistanceTransform::Lower(std::uint32_t p, std::vector<std::uint32_t>* changed) {
  const Label o = label_[p];
  const int px = static_cast<int>(p % static_cast<std::uint32_t>(stride_)) - 1;
  const int py = static_cast<int>(p / static_cast<std::uint32_t>(stride_)) - 1;
  // p's offset from its site; |offset| <= 32001 per axis, so squares and sums fit in int64.
  const std::int64_t ox = px - o.x;
  const std::int64_t oy = py - o.y;
  for (int k = 0; k < 8; ++k) {
    const auto n = static_cast<std::uint32_t>(static_cast<std::int64_t>(p) + offsets_[k]);
    if (flags_[n] & (kRing | kRaise)) continue;
    const std::int64_t d = Sq(ox + kDx[k]) + Sq(oy + kDy[k]);
    const std::int32_t cur = sqdist_[n];
    if (d > cur) continue;  // the common case: no improvement
    if (d == cur) {
      const Label l = label_[n];
      if (!(o.x < l.x || (o.x == l.x && o.y < l.y))) continue;
    }
    if (d > max_sqdist_) continue;
    sqdist_[n] = static_cast<std::int32_t>(d);
    label_[n] = o;
    Push(sqdist_[n], n);
    MarkChanged(n, changed);
  }
}

}  // namespace voronoi_internal
}  // namespace rteb
