// Private: the preallocated containers of the hybrid A* search (no allocation per node once
// they have grown to the size a search needs; they are kept between Plan calls).
#pragma once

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
  int parent = -1;        // node index, -1 for the start
  int primitive = -1;     // index into the primitive table, -1 for the start
  int heap_index = -1;    // position in the open list, -1 when not in it
  std::int8_t direction = 0;  // +1 forward, -1 backward, 0 start
  bool closed = false;
};

/// Open-addressing hash table from a bin key to a node index. Reset() is O(1) (generation
/// stamps); the table doubles when it gets half full.
class BinTable {
 public:
  void Reset() {
    if (keys_.empty()) Resize(std::size_t{1} << 15);
    ++stamp_;
    if (stamp_ == 0) {  // wrapped: forget every old generation
      std::fill(stamps_.begin(), stamps_.end(), 0u);
      stamp_ = 1;
    }
    count_ = 0;
  }

  /// The slot holding `key`'s node index; when the key is new, *inserted is true and the slot
  /// holds -1.
  int* FindOrInsert(std::uint64_t key, bool* inserted) {
    if (2 * (count_ + 1) > keys_.size()) Grow();
    std::size_t i = Hash(key) & mask_;
    while (stamps_[i] == stamp_) {
      if (keys_[i] == key) {
        *inserted = false;
        return &values_[i];
      }
      i = (i + 1) & mask_;
    }
    stamps_[i] = stamp_;
    keys_[i] = key;
    values_[i] = -1;
    ++count_;
    *inserted = true;
    return &values_[i];
  }

 private:
  static std::size_t Hash(std::uint64_t k) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return static_cast<std::size_t>(k);
  }
  void Resize(std::size_t n) {
    keys_.assign(n, 0);
    values_.assign(n, -1);
    stamps_.assign(n, 0u);
    mask_ = n - 1;
  }
  void Grow() {
    std::vector<std::uint64_t> old_keys;
    std::vector<int> old_values;
    old_keys.reserve(count_);
    old_values.reserve(count_);
    for (std::size_t i = 0; i < keys_.size(); ++i) {
      if (stamps_[i] == stamp_) {
        old_keys.push_back(keys_[i]);
        old_values.push_back(values_[i]);
      }
    }
    Resize(keys_.size() * 2);
    stamp_ = 1;
    count_ = 0;
    for (std::size_t j = 0; j < old_keys.size(); ++j) {
      bool inserted;
      *FindOrInsert(old_keys[j], &inserted) = old_values[j];
    }
  }

  std::vector<std::uint64_t> keys_;
  std::vector<int> values_;
  std::vector<std::uint32_t> stamps_;
  std::size_t mask_ = 0;
  std::size_t count_ = 0;
  std::uint32_t stamp_ = 0;
};

/// Indexed binary min-heap of node indices ordered by (f, -g); supports decrease-key through
/// Node::heap_index.
class OpenList {
 public:
  void Clear() { heap_.clear(); }
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }

  void Push(std::vector<Node>& nodes, int n) {
    heap_.push_back(n);
    nodes[static_cast<std::size_t>(n)].heap_index = static_cast<int>(heap_.size() - 1);
    SiftUp(nodes, heap_.size() - 1);
  }
  /// Restores the order after nodes[n].f decreased.
  void Decreased(std::vector<Node>& nodes, int n) {
    SiftUp(nodes, static_cast<std::size_t>(nodes[static_cast<std::size_t>(n)].heap_index));
  }
  int Pop(std::vector<Node>& nodes) {
    const int top = heap_.front();
    nodes[static_cast<std::size_t>(top)].heap_index = -1;
    const int last = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) {
      heap_[0] = last;
      nodes[static_cast<std::size_t>(last)].heap_index = 0;
      SiftDown(nodes, 0);
    }
    return top;
  }

 private:
  static bool Before(const Node& a, const Node& b) { return a.f < b.f || (a.f == b.f && a.g > b.g); }
  void Place(std::vector<Node>& nodes, std::size_t i, int n) {
    heap_[i] = n;
    nodes[static_cast<std::size_t>(n)].heap_index = static_cast<int>(i);
  }
  void SiftUp(std::vector<Node>& nodes, std::size_t i) {
    const int n = heap_[i];
    while (i > 0) {
      const std::size_t p = (i - 1) / 2;
      if (!Before(nodes[static_cast<std::size_t>(n)], nodes[static_cast<std::size_t>(heap_[p])])) break;
      Place(nodes, i, heap_[p]);
      i = p;
    }
    Place(nodes, i, n);
  }
  void SiftDown(std::vector<Node>& nodes, std::size_t i) {
    const int n = heap_[i];
    const std::size_t size = heap_.size();
    while (true) {
      std::size_t c = 2 * i + 1;
      if (c >= size) break;
      if (c + 1 < size &&
          Before(nodes[static_cast<std::size_t>(heap_[c + 1])], nodes[static_cast<std::size_t>(heap_[c])]))
        ++c;
      if (!Before(nodes[static_cast<std::size_t>(heap_[c])], nodes[static_cast<std::size_t>(n)])) break;
      Place(nodes, i, heap_[c]);
      i = c;
    }
    Place(nodes, i, n);
  }

  std::vector<int> heap_;
};

}  // namespace hybrid_astar_detail
}  // namespace rteb
