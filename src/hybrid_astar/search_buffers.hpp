// Private: the preallocated containers of the hybrid A* search (no allocation per node once
// they have grown to the size a search needs; they are kept between Plan calls).
#pragma once

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#if defined(__GNUC__) || defined(__clang__)
#define RTEB_HYBRID_ASTAR_LIKELY(x) __builtin_expect(!!(x), 1)
#else
#define RTEB_HYBRID_ASTAR_LIKELY(x) (x)
#endif

namespace rteb {
namespace hybrid_astar_detail {

/// A search node: a continuous pose in its (x, y, theta) bin, with the control that reached it.
struct Node {
  double x = 0.0, y = 0.0, theta = 0.0;
  double g = 0.0;  // cost from the start (its f = g + h lives in the open list)
  double steering = 0.0;
  double clearance = 0.0;  // certified free distance of the body at this pose (>= 0), metres
  // An upper bound on the Reeds–Shepp distance from this pose to the goal, metres: the length of
  // the last shot computed on the way here plus the primitives driven since (+infinity before
  // any). Lets a shot that the shot bound rules out be skipped without computing it.
  double goal_distance_bound = std::numeric_limits<double>::infinity();
  int parent = -1;        // node index, -1 for the start
  int primitive = -1;     // index into the primitive table, -1 for the start
  std::int8_t direction = 0;  // +1 forward, -1 backward, 0 start
  // Reached through a motion that collides on a map updated since it was traced (Resume): the
  // node and everything grown from it are out of the search (its bin is free again).
  bool stale = false;
  // The map epoch (HybridAStar::Impl::epoch) its motion from the parent is known free on.
  std::uint32_t epoch = 0;
};

/// What the search keeps of one (x, y, theta) bin: the node that holds it and a cost g that
/// encodes the bin's state, so that the child loop decides with one comparison (a child enters
/// or improves its bin iff its cost is below g) without touching the node pool: +infinity for a
/// new bin (node -1), the holding node's g while it is open, and -infinity once it is closed or
/// when the goal is unreachable from it.
struct BinRecord {
  double g;
  std::int32_t node;
  std::uint32_t stamp;  // the BinIndex's generation; not for the search
};

/// The bins of one search: (ix, iy, it) integer bin coordinates to a BinRecord.
///
/// Inside the extent given to Reset (the map's bins) the records lie in one dense array,
/// heading fastest, then x, then y: the children of one expansion land in a few nearby blocks
/// of memory, where a hashed table scatters them over the whole table (its probes missed the
/// cache on a third of wall50's search). Keys outside that extent, and every key when the
/// extent has more than `max_dense_bins` bins, go to an open-addressing hash table. Both are
/// reset in O(1) by generation stamps and only grow, so a planner that is kept allocates
/// nothing once its buffers fit the map.
class BinIndex {
 public:
  /// An empty index (every key hashed until the first Reset with an extent).
  explicit BinIndex(std::size_t max_dense_bins = std::size_t{1} << 22) : max_dense_(max_dense_bins) {
    Reset(0, 0, 0, 0, 1);
  }

  /// Forgets every record and sets the dense extent to [ix0, ix0 + nx) x [iy0, iy0 + ny) x
  /// [0, headings).
  void Reset(std::int64_t ix0, std::int64_t iy0, std::int64_t nx, std::int64_t ny, int headings) {
    ix0_ = ix0;
    iy0_ = iy0;
    nx_ = std::max<std::int64_t>(nx, 0);
    ny_ = std::max<std::int64_t>(ny, 0);
    headings_ = std::max(headings, 1);
    const double wanted = static_cast<double>(nx_) * static_cast<double>(ny_) * headings_;
    if (wanted > static_cast<double>(max_dense_)) nx_ = ny_ = 0;  // all keys hashed
    const auto n = static_cast<std::size_t>(nx_ * ny_ * headings_);
    if (dense_.size() < n) {
      dense_.assign(n, BinRecord{0.0, -1, 0u});
      dense_stamp_ = 0;
    }
    if (++dense_stamp_ == 0) {  // wrapped: forget every old generation
      for (BinRecord& d : dense_) d.stamp = 0;
      dense_stamp_ = 1;
    }
    hashed_.Reset();
  }

  /// True when the dense array holds (ix, iy); false when such keys are hashed.
  bool IsDense(std::int64_t ix, std::int64_t iy) const {
    // (One unsigned comparison an axis: a key below the extent wraps to a huge offset.)
    return static_cast<std::uint64_t>(ix - ix0_) < static_cast<std::uint64_t>(nx_) &&
           static_cast<std::uint64_t>(iy - iy0_) < static_cast<std::uint64_t>(ny_);
  }

  /// The record of bin (ix, iy, it), it in [0, headings); when the bin is new, *inserted is true
  /// and the record is {+infinity, -1}.
  BinRecord* FindOrInsert(std::int64_t ix, std::int64_t iy, int it, bool* inserted) {
    if (IsDense(ix, iy)) {
      BinRecord& d = dense_[DenseIndex(ix, iy, it)];
      *inserted = d.stamp != dense_stamp_;
      if (*inserted) d = BinRecord{kNew, -1, dense_stamp_};
      return &d;
    }
    return hashed_.FindOrInsert(Key(ix, iy, it), inserted);
  }

  /// Where a key lives in the dense array, or kNoSlot when it is hashed; read the record with
  /// CostAt / AtSlot (valid until the next Reset).
  static constexpr std::size_t kNoSlot = ~std::size_t{0};
  std::size_t Slot(std::int64_t ix, std::int64_t iy, int it) const {
    return IsDense(ix, iy) ? DenseIndex(ix, iy, it) : kNoSlot;
  }
  /// The dense box: bins [x0, x0 + nx) x [y0, y0 + ny), every heading (nx = ny = 0: all hashed).
  std::int64_t dense_x0() const { return ix0_; }
  std::int64_t dense_y0() const { return iy0_; }
  std::int64_t dense_nx() const { return nx_; }
  std::int64_t dense_ny() const { return ny_; }
  /// The g of the dense slot's record when it is in use, otherwise +infinity.
  double CostAt(std::size_t slot) const {
    const BinRecord& d = dense_[slot];
    return d.stamp == dense_stamp_ ? d.g : kNew;
  }
  /// The dense slot's record, put in use as FindOrInsert does.
  BinRecord* AtSlot(std::size_t slot) {
    BinRecord& d = dense_[slot];
    if (d.stamp != dense_stamp_) d = BinRecord{kNew, -1, dense_stamp_};
    return &d;
  }

  /// The record of bin (ix, iy, it) when the bin is in use, otherwise nullptr (nothing is
  /// inserted).
  const BinRecord* Find(std::int64_t ix, std::int64_t iy, int it) const {
    if (IsDense(ix, iy)) {
      const BinRecord& d = dense_[DenseIndex(ix, iy, it)];
      return d.stamp == dense_stamp_ ? &d : nullptr;
    }
    return hashed_.Find(Key(ix, iy, it));
  }

 private:
  static constexpr double kNew = std::numeric_limits<double>::infinity();

  // Position of a dense key (IsDense(ix, iy)): heading fastest, then x, then y.
  std::size_t DenseIndex(std::int64_t ix, std::int64_t iy, int it) const {
    return static_cast<std::size_t>(((iy - iy0_) * nx_ + (ix - ix0_)) * headings_ + it);
  }

  // Open addressing with linear probing; doubles when half full.
  class HashTable {
   public:
    void Reset() {
      if (slots_.empty()) Resize(std::size_t{1} << 10);
      if (++stamp_ == 0) {
        for (Slot& s : slots_) s.record.stamp = 0;
        stamp_ = 1;
      }
      count_ = 0;
    }
    const BinRecord* Find(std::uint64_t key) const {
      for (std::size_t i = Hash(key) & mask_; slots_[i].record.stamp == stamp_; i = (i + 1) & mask_)
        if (slots_[i].key == key) return &slots_[i].record;
      return nullptr;
    }
    BinRecord* FindOrInsert(std::uint64_t key, bool* inserted) {
      if (2 * (count_ + 1) > slots_.size()) Grow();
      std::size_t i = Hash(key) & mask_;
      while (slots_[i].record.stamp == stamp_) {
        if (slots_[i].key == key) {
          *inserted = false;
          return &slots_[i].record;
        }
        i = (i + 1) & mask_;
      }
      slots_[i] = {key, {kNew, -1, stamp_}};
      ++count_;
      *inserted = true;
      return &slots_[i].record;
    }

   private:
    struct Slot {
      std::uint64_t key;
      BinRecord record;
    };
    static std::size_t Hash(std::uint64_t k) {
      k ^= k >> 33;
      k *= 0xff51afd7ed558ccdULL;
      k ^= k >> 33;
      return static_cast<std::size_t>(k);
    }
    void Resize(std::size_t n) {
      slots_.assign(n, Slot{0, {0.0, -1, 0u}});
      mask_ = n - 1;
    }
    void Grow() {
      std::vector<Slot> old;
      old.reserve(count_);
      for (const Slot& s : slots_)
        if (s.record.stamp == stamp_) old.push_back(s);
      Resize(slots_.size() * 2);
      stamp_ = 1;
      count_ = 0;
      for (const Slot& s : old) {
        bool inserted;
        BinRecord* r = FindOrInsert(s.key, &inserted);
        r->g = s.record.g;
        r->node = s.record.node;
      }
    }

    std::vector<Slot> slots_;
    std::size_t mask_ = 0;
    std::size_t count_ = 0;
    std::uint32_t stamp_ = 0;
  };

  // 22 bits for each of x and y (offset so that negative bins fit), 20 for the heading.
  static std::uint64_t Key(std::int64_t ix, std::int64_t iy, int it) {
    constexpr std::int64_t kOffset = std::int64_t{1} << 21;
    const auto ux = static_cast<std::uint64_t>((ix + kOffset) & 0x3FFFFF);
    const auto uy = static_cast<std::uint64_t>((iy + kOffset) & 0x3FFFFF);
    return (ux << 42) | (uy << 20) | static_cast<std::uint64_t>(it);
  }

  std::size_t max_dense_;
  std::vector<BinRecord> dense_;
  std::uint32_t dense_stamp_ = 0;
  std::int64_t ix0_ = 0, iy0_ = 0, nx_ = 0, ny_ = 0;
  int headings_ = 1;
  HashTable hashed_;
};

/// The open list: an indexed 4-ary min-heap holding each open node once. Its order is a strict
/// total one, (f, then larger g, then smaller node index), so the order of expansion does not
/// depend on how the heap lays out equal keys. A node whose key changes moves in place (Update)
/// instead of being pushed again, so Pop never meets a stale entry; four children a level halve
/// the depth of a binary heap.
class OpenList {
 public:
  void Clear() { heap_.clear(); }

  /// Adds `node`, which is not in the list, with key (f, g).
  void Push(double f, double g, int node) {
    const auto n = static_cast<std::size_t>(node);
    if (g_.size() <= n) {
      g_.resize(std::max<std::size_t>(n + 1, 2 * g_.size()));
      position_.resize(g_.size());
    }
    assert(!Contains(node) && "OpenList::Push: the node is already in the list");
    g_[n] = g;
    heap_.push_back({f, node});
    SiftUp(heap_.size() - 1, heap_.back());
  }

  /// Changes the key of `node`, which is in the list, to (f, g). (A cheaper path to a bin can
  /// move its node to a pose farther from the goal, so f may rise while g falls.)
  void Update(double f, double g, int node) {
    assert(Contains(node) && "OpenList::Update: the node is not in the list");
    const auto n = static_cast<std::size_t>(node);
    const std::size_t i = position_[n];
    const Entry old = heap_[i];
    const double old_g = g_[n];
    g_[n] = g;
    const Entry e{f, node};
    if (f < old.f || (f == old.f && g > old_g)) SiftUp(i, e);
    else SiftDown(i, e);
  }

  /// True when `node` is in the list.
  bool Contains(int node) const {
    const auto n = static_cast<std::size_t>(node);
    return n < position_.size() && position_[n] < heap_.size() && heap_[position_[n]].node == node;
  }

  /// Removes and returns the node with the least key, or -1 when the list is empty.
  int Pop() {
    if (heap_.empty()) return -1;
    const int top = heap_.front().node;
    const Entry last = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) SiftDown(0, last);
    return top;
  }

 private:
  struct Entry {
    double f;
    int node;
  };
  static constexpr std::size_t kArity = 4;

  bool Before(const Entry& a, const Entry& b) const {
    // Ties are rare: the common case is one comparison whose result the callers select with.
    if (RTEB_HYBRID_ASTAR_LIKELY(a.f != b.f)) return a.f < b.f;
    const double ga = g_[static_cast<std::size_t>(a.node)], gb = g_[static_cast<std::size_t>(b.node)];
    return ga > gb || (ga == gb && a.node < b.node);
  }
  void Place(std::size_t i, const Entry& e) {
    heap_[i] = e;
    position_[static_cast<std::size_t>(e.node)] = static_cast<std::uint32_t>(i);
  }
  void SiftUp(std::size_t i, Entry e) {
    while (i > 0) {
      const std::size_t parent = (i - 1) / kArity;
      if (!Before(e, heap_[parent])) break;
      Place(i, heap_[parent]);
      i = parent;
    }
    Place(i, e);
  }
  // Puts `e` at index i and moves it down to its place.
  void SiftDown(std::size_t i, Entry e) {
    const std::size_t n = heap_.size();
    while (true) {
      const std::size_t first = kArity * i + 1;
      if (first >= n) break;
      const std::size_t end = std::min(first + kArity, n);
      std::size_t best = first;
      for (std::size_t k = first + 1; k < end; ++k) best = Before(heap_[k], heap_[best]) ? k : best;
      if (!Before(heap_[best], e)) break;
      Place(i, heap_[best]);
      i = best;
    }
    Place(i, e);
  }

  std::vector<Entry> heap_;
  std::vector<double> g_;                // per node: its g while it is in the list
  std::vector<std::uint32_t> position_;  // per node: its index in heap_ while it is in the list
};

}  // namespace hybrid_astar_detail
}  // namespace rteb
