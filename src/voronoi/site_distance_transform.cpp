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

  // Phase 2, per row: lower envelope of the parabolas (x - u)^2 + g(u)^2 (Meijster et al.).
  env_site_.resize(static_cast<std::size_t>(w) + 2);
  env_start_.resize(static_cast<std::size_t>(w) + 2);
  env_g2_.resize(static_cast<std::size_t>(w) + 2);
  std::int32_t* s = env_site_.data();
  std::int32_t* t = env_start_.data();
  std::int64_t* g2 = env_g2_.data();
  for (int y = 0; y < h; ++y) {
    const std::int32_t* row = col + static_cast<std::size_t>(y) * w;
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
      const std::int64_t start = static_cast<std::int64_t>(std::floor(sep)) + 1;
      if (start < w) {
        ++q;
        s[q] = u;
        t[q] = static_cast<std::int32_t>(start);
        g2[q] = gu2;
      }
    };
    if (ring_sites_) add(-1, 0);
    for (int x = 0; x < w; ++x) {
      const std::int32_t r = row[x];
      if (r != kNoRow) add(x, Sq(r - y));
    }
    if (ring_sites_) add(w, 0);

    std::int32_t* out_d = &sqdist_[Pad(0, y)];
    Label* out_l = &label_[Pad(0, y)];
    if (q < 0) {
      std::fill(out_d, out_d + w, kInfSq);
      std::fill(out_l, out_l + w, kNone);
      continue;
    }
    for (int x = w - 1; x >= 0; --x) {
      const std::int32_t u = s[q];
      const std::int64_t d = Sq(x - u) + g2[q];
      if (d <= max_sqdist_) {
        out_d[x] = static_cast<std::int32_t>(d);
        const std::int32_t ly = (u < 0 || u >= w) ? y : row[u];
        out_l[x] = Label{static_cast<std::int16_t>(u), static_cast<std::int16_t>(ly)};
      } else {
        out_d[x] = kInfSq;
        out_l[x] = kNone;
      }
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
