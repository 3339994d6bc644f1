#include "site_distance_transform.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace rteb {
namespace voronoi_internal {
namespace {

// Row of "no site in this column" in the column pass; far enough that |kNoRow - y| never wins.
constexpr std::int32_t kNoRow = -(1 << 28);
constexpr Label kNone{kNoLabel, kNoLabel};
constexpr int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};

inline std::int64_t Sq(std::int64_t v) { return v * v; }

// Ties between equally near sites go to the smallest (x, then y), in the full transform (by the
// order of its sweeps) and in the wavefront alike, so that both give the same labels.
inline bool Better(std::int64_t d, Label l, std::int32_t cur_d, Label cur_l) {
  return d < cur_d || (d == cur_d && (l.x < cur_l.x || (l.x == cur_l.x && l.y < cur_l.y)));
}

}  // namespace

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
  heap_.clear();
  pending_.clear();
  auto ring = [&](int x, int y) {
    const std::size_t p = Pad(x, y);
    // Ring cells hold distance 0 so that the wavefront never writes them.
    sqdist_[p] = 0;
    flags_[p] = static_cast<std::uint8_t>(kRing | (ring_sites ? kSite : 0));
    if (ring_sites) label_[p] = Label{static_cast<std::int16_t>(x), static_cast<std::int16_t>(y)};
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
}

void SiteDistanceTransform::FullBuild() {
  const int w = width_;
  const int h = height_;
  heap_.clear();
  pending_.clear();
  column_site_row_.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  std::int32_t* col = column_site_row_.data();

  // Phase 1, per column: the row of the nearest site in the same column (two sweeps over the
  // rows, so that memory is read row by row).
  const std::int32_t above_init = ring_sites_ ? -1 : kNoRow;
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* f = &flags_[Pad(0, y)];
    std::int32_t* row = col + static_cast<std::size_t>(y) * w;
    const std::int32_t* prev = y > 0 ? row - w : nullptr;
    if (prev != nullptr) {
      for (int x = 0; x < w; ++x) row[x] = (f[x] & kSite) ? y : prev[x];
    } else {
      for (int x = 0; x < w; ++x) row[x] = (f[x] & kSite) ? y : above_init;
    }
  }
  const std::int32_t below_init = ring_sites_ ? h : kNoRow;
  for (int y = h - 1; y >= 0; --y) {
    std::int32_t* row = col + static_cast<std::size_t>(y) * w;
    const std::int32_t* next = y + 1 < h ? row + w : nullptr;
    for (int x = 0; x < w; ++x) {
      const std::int32_t cand = next != nullptr ? next[x] : below_init;
      const std::int32_t cur = row[x];
      if (std::abs(cand - y) < std::abs(cur - y)) row[x] = cand;
    }
  }

  // Phase 2, per row: d^2(x) = min_u (x - u)^2 + g(u)^2 over the columns u (with the wall columns
  // -1 and w when the ring is a wall). Rows whose g values are small — the common case in
  // cluttered maps — are solved by scanning outwards from each x until (x - u)^2 exceeds the
  // best value found, which costs at most g(x) steps per cell; other rows by the lower envelope
  // of the parabolas (Meijster, Roerdink and Hesselink 2000), linear per row. Both are exact and
  // break ties towards the smaller column (the column pass already prefers the smaller row).
  constexpr std::int64_t kBig = std::int64_t{1} << 40;
  constexpr std::int32_t kBig32 = std::int32_t{1} << 30;  // > 32001^2: "no site" in int32
  constexpr int kWin = 4;
  env_site_.resize(static_cast<std::size_t>(w) + 2);
  env_start_.resize(static_cast<std::size_t>(w) + 2);
  env_g2_.resize(static_cast<std::size_t>(w) + 2);
  row_g2_.resize(static_cast<std::size_t>(w) + 2);
  win_g2_.resize(static_cast<std::size_t>(w) + 2 + 2 * kWin);
  win_best_.resize(static_cast<std::size_t>(w));
  win_arg_.resize(static_cast<std::size_t>(w));
  std::int32_t* s = env_site_.data();
  std::int32_t* t = env_start_.data();
  std::int64_t* g2 = env_g2_.data();
  std::int64_t* G = row_g2_.data();  // G[u + 1] = g(u)^2, u in [-1, w]
  const std::int64_t scan_budget = 8 * static_cast<std::int64_t>(w) + 64;
  for (int y = 0; y < h; ++y) {
    const std::int32_t* row = col + static_cast<std::size_t>(y) * w;
    std::int32_t* out_d = &sqdist_[Pad(0, y)];
    Label* out_l = &label_[Pad(0, y)];
    auto emit = [&](int x, std::int64_t d, std::int32_t u) {
      if (d <= max_sqdist_) {
        out_d[x] = static_cast<std::int32_t>(d);
        const std::int32_t ly = (u < 0 || u >= w) ? y : row[u];
        out_l[x] = Label{static_cast<std::int16_t>(u), static_cast<std::int16_t>(ly)};
      } else {
        out_d[x] = kInfSq;
        out_l[x] = kNone;
      }
    };
    G[0] = ring_sites_ ? 0 : kBig;
    G[w + 1] = ring_sites_ ? 0 : kBig;
    std::int64_t work = 0;
    for (int x = 0; x < w; ++x) {
      const std::int32_t r = row[x];
      const std::int64_t g = r == kNoRow ? w : std::abs(r - y);
      G[x + 1] = r == kNoRow ? kBig : g * g;
      work += std::min<std::int64_t>(g, w);
    }

    if (work <= scan_budget) {
      // Window pass: the best of the columns x - kWin .. x + kWin for every x at once, in
      // increasing column order with a strict comparison (ties keep the smaller column). Plain
      // int32 arrays so that the compiler vectorises it.
      std::int32_t* G32 = win_g2_.data();  // G32[u + 1 + kWin] = min(g(u)^2, kBig32)
      for (int u = -1 - kWin; u <= w + kWin; ++u) {
        const bool inside = u >= -1 && u <= w;
        G32[u + 1 + kWin] = inside ? static_cast<std::int32_t>(std::min<std::int64_t>(G[u + 1], kBig32)) : kBig32;
      }
      std::int32_t* best = win_best_.data();
      std::int32_t* arg = win_arg_.data();
      for (int x = 0; x < w; ++x) {
        best[x] = kBig32 + kWin * kWin + 1;
        arg[x] = x;
      }
      for (int k = -kWin; k <= kWin; ++k) {
        const std::int32_t k2 = k * k;
        const std::int32_t* gk = G32 + 1 + kWin + k;
        for (int x = 0; x < w; ++x) {
          const std::int32_t f = k2 + gk[x];
          const bool lt = f < best[x];
          best[x] = lt ? f : best[x];
          arg[x] = lt ? x + k : arg[x];
        }
      }
      constexpr std::int64_t kReach = static_cast<std::int64_t>(kWin + 1) * (kWin + 1);
      for (int x = 0; x < w; ++x) {
        std::int64_t b = best[x] >= kBig32 ? kBig : best[x];
        std::int32_t bu = arg[x];
        if (b >= kReach) {
          // Columns farther than kWin may still win (or tie from the left): scan outwards.
          for (std::int32_t k = kWin + 1;; ++k) {
            const std::int64_t k2 = static_cast<std::int64_t>(k) * k;
            if (k2 > b) break;
            const std::int32_t ul = x - k;
            const std::int32_t ur = x + k;
            if (ul >= -1) {
              const std::int64_t f = k2 + G[ul + 1];
              if (f <= b) {  // a tie goes to the smaller column
                b = f;
                bu = ul;
              }
            }
            if (ur <= w) {
              const std::int64_t f = k2 + G[ur + 1];
              if (f < b) {
                b = f;
                bu = ur;
              }
            }
            if (ul < -1 && ur > w) break;
          }
        }
        if (b >= kBig) {
          out_d[x] = kInfSq;
          out_l[x] = kNone;
        } else {
          emit(x, b, bu);
        }
      }
      continue;
    }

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
    for (int u = -1; u <= w; ++u) {
      if (G[u + 1] < kBig) add(u, G[u + 1]);
    }
    if (q < 0) {
      std::fill(out_d, out_d + w, kInfSq);
      std::fill(out_l, out_l + w, kNone);
      continue;
    }
    for (int x = w - 1; x >= 0; --x) {
      const std::int32_t u = s[q];
      emit(x, Sq(x - u) + g2[q], u);
      if (x == t[q]) --q;
    }
  }
}

void SiteDistanceTransform::Push(std::int32_t key, std::uint32_t p) {
  heap_.push_back(Entry{key, p});
  std::push_heap(heap_.begin(), heap_.end(), [](const Entry& a, const Entry& b) { return a.key > b.key; });
}

SiteDistanceTransform::Entry SiteDistanceTransform::Pop() {
  std::pop_heap(heap_.begin(), heap_.end(), [](const Entry& a, const Entry& b) { return a.key > b.key; });
  const Entry e = heap_.back();
  heap_.pop_back();
  return e;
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
  for (int k = 0; k < 8; ++k) {
    const auto n = static_cast<std::uint32_t>(static_cast<std::int64_t>(p) + offsets_[k]);
    if (flags_[n] & (kRing | kRaise)) continue;
    const std::int64_t d = Sq(px + kDx[k] - o.x) + Sq(py + kDy[k] - o.y);
    if (Better(d, o, sqdist_[n], label_[n]) && d <= max_sqdist_) {
      sqdist_[n] = static_cast<std::int32_t>(d);
      label_[n] = o;
      Push(sqdist_[n], n);
      MarkChanged(n, changed);
    }
  }
}

}  // namespace voronoi_internal
}  // namespace rteb
