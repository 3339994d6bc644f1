// Private: the preallocated containers of the hybrid A* search (no allocation per node once
// they have grown to the size a search needs; they are kept between Plan calls).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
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

/// Open-addressing hash table from a bin key to a node index, one 16-byte slot per entry (one
/// cache line touched per probe). Reset() is O(1) (generation stamps); the table doubles when
/// it gets half full.
class BinTable {
 public:
  void Reset() {
    if (slots_.empty()) Resize(std::size_t{1} << 15);
    ++stamp_;
    if (stamp_ == 0) {  // wrapped: forget every old generation
      for (Slot& s : slots_) s.stamp = 0;
      stamp_ = 1;
    }
    count_ = 0;
  }

  /// The slot holding `key`'s node index; when the key is new, *inserted is true and the slot
  /// holds -1.
  int* FindOrInsert(std::uint64_t key, bool* inserted) {
    if (2 * (count_ + 1) > slots_.size()) Grow();
    std::size_t i = Hash(key) & mask_;
    while (slots_[i].stamp == stamp_) {
      if (slots_[i].key == key) {
        *inserted = false;
        return &slots_[i].value;
      }
      i = (i + 1) & mask_;
    }
    slots_[i] = {key, -1, stamp_};
    ++count_;
    *inserted = true;
    return &slots_[i].value;
  }

 private:
  struct Slot {
    std::uint64_t key;
    int value;
    std::uint32_t stamp;
  };
  static std::size_t Hash(std::uint64_t k) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return static_cast<std::size_t>(k);
  }
  void Resize(std::size_t n) {
    slots_.assign(n, Slot{0, -1, 0u});
    mask_ = n - 1;
  }
  void Grow() {
    std::vector<Slot> old;
    old.reserve(count_);
    for (const Slot& s : slots_)
      if (s.stamp == stamp_) old.push_back(s);
    Resize(slots_.size() * 2);
    stamp_ = 1;
    count_ = 0;
    for (const Slot& s : old) {
      bool inserted;
      *FindOrInsert(s.key, &inserted) = s.value;
    }
  }

  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t count_ = 0;
  std::uint32_t stamp_ = 0;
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
    std::push_heap(heap_.begin(), heap_.end(), After);
  }
  /// The best live node, or -1 when none is left.
  int Pop(const std::vector<Node>& nodes) {
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), After);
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
  // Heap order: "a comes after b" (std::push_heap builds a max-heap of this relation).
  static bool After(const Entry& a, const Entry& b) { return a.f > b.f || (a.f == b.f && a.g < b.g); }

  std::vector<Entry> heap_;
};

}  // namespace hybrid_astar_detail
}  // namespace rteb
