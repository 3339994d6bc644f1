// Private: the preallocated containers of the hybrid A* search (no allocation per node once
// they have grown to the size a search needs; they are kept between Plan calls).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace rteb {
namespace hybrid_astar_detail {

/// A search node: a continuous pose in its (x, y, theta) bin, with the control that reached it.
struct Node {
  double x = 0.0, y = 0.0, theta = 0.0;
  double g = 0.0, f = 0.0;
  double steering = 0.0;
  double clearance = 0.0;  // certified free distance of the body at this pose (>= 0), metres
  int parent = -1;        // node index, -1 for the start
  int primitive = -1;     // index into the primitive table, -1 for the start
  std::int8_t direction = 0;  // +1 forward, -1 backward, 0 start
  bool closed = false;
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
    return ix >= ix0_ && iy >= iy0_ && ix - ix0_ < nx_ && iy - iy0_ < ny_;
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

/// The open list: a binary min-heap of (f, g, node) entries ordered by f, then larger g. A node
/// whose cost drops is pushed again ("lazy decrease-key"); Pop skips entries that are stale
/// (the node was closed or improved since), so keys are compared without touching the node
/// pool.
class OpenList {
 public:
  void Clear() { heap_.clear(); }
  void Push(double f, double g, int node) {
    heap_.push_back({f, g, node});
    std::push_heap(heap_.begin(), heap_.end(), After());
  }
  /// The best live node, or -1 when none is left.
  int Pop(const std::vector<Node>& nodes) {
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), After());
      const Entry e = heap_.back();
      heap_.pop_back();
      const Node& n = nodes[static_cast<std::size_t>(e.node)];
      if (!n.closed && n.g == e.g) return e.node;
    }
    return -1;
  }

 private:
  struct Entry {
    double f;
    double g;
    int node;
  };
  // Heap order: "a comes after b" (std::push_heap builds a max-heap of this relation). A
  // function object, so that the heap algorithms inline it.
  struct After {
    bool operator()(const Entry& a, const Entry& b) const { return a.f > b.f || (a.f == b.f && a.g < b.g); }
  };

  std::vector<Entry> heap_;
};

}  // namespace hybrid_astar_detail
}  // namespace rteb
