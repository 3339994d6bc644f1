// The hybrid A* search's open list (a private header of rteb::hybrid_astar): an indexed 4-ary
// heap whose order is (f, then larger g, then smaller node index), checked against a std::set
// of the same keys under pushes, key changes that move a node up or down, and pops.
#include <algorithm>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "search_buffers.hpp"

namespace rteb {
namespace hybrid_astar_detail {
namespace {

// The open list's order as a set key: smallest f first, then the larger g, then the smaller node.
using Key = std::tuple<double, double, int>;
Key KeyOf(double f, double g, int node) { return Key{f, -g, node}; }

TEST(OpenList, PopsInKeyOrderWithTiesBrokenByGThenNode) {
  OpenList open;
  open.Push(2.0, 1.0, 0);
  open.Push(1.0, 0.5, 1);
  open.Push(2.0, 1.5, 2);  // same f as node 0, larger g: first
  open.Push(2.0, 1.0, 3);  // same f and g as node 0: after it
  open.Push(0.5, 0.0, 4);
  std::vector<int> order;
  for (int n = open.Pop(); n >= 0; n = open.Pop()) order.push_back(n);
  EXPECT_EQ(order, (std::vector<int>{4, 1, 2, 0, 3}));
  EXPECT_EQ(open.Pop(), -1);
}

TEST(OpenList, ContainsTheOpenNodesOnly) {
  OpenList open;
  EXPECT_FALSE(open.Contains(0));
  open.Push(1.0, 0.0, 0);
  open.Push(2.0, 0.0, 1);
  EXPECT_TRUE(open.Contains(0));
  EXPECT_TRUE(open.Contains(1));
  EXPECT_FALSE(open.Contains(2));
  EXPECT_EQ(open.Pop(), 0);
  EXPECT_FALSE(open.Contains(0));
  EXPECT_TRUE(open.Contains(1));
  open.Clear();
  EXPECT_FALSE(open.Contains(1));
}

TEST(OpenList, UpdateMovesANodeUpOrDown) {
  OpenList open;
  for (int n = 0; n < 20; ++n) open.Push(10.0 + n, 1.0, n);
  open.Update(100.0, 0.8, 0);  // f rises while g falls (the node moved within its bin): to the back
  EXPECT_EQ(open.Pop(), 1);
  open.Update(0.5, 0.9, 17);  // f falls: to the front
  EXPECT_EQ(open.Pop(), 17);
  std::vector<int> order;
  for (int n = open.Pop(); n >= 0; n = open.Pop()) order.push_back(n);
  ASSERT_EQ(order.size(), 18u);
  EXPECT_EQ(order.front(), 2);
  EXPECT_EQ(order.back(), 0);
}

// Random pushes, updates in both directions and pops, with many equal f values so that the
// tie-breaks decide; every pop must be the set's first key, whatever the heap's layout.
TEST(OpenList, MatchesAnOrderedSetUnderRandomOperations) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> small(0, 15), op(0, 9);
  OpenList open;  // one list for every round: Clear must forget the last round's nodes
  for (int round = 0; round < 3; ++round) {
    open.Clear();
    std::set<Key> reference;
    std::vector<Key> key_of;  // per node, its current key while it is open
    std::vector<int> live;    // the open nodes
    for (int step = 0; step < 10000; ++step) {
      const int what = op(rng);
      if (what < 5 || live.empty()) {  // a new node
        const int node = static_cast<int>(key_of.size());
        const double f = small(rng), g = small(rng) * 0.5;
        open.Push(f, g, node);
        key_of.push_back(KeyOf(f, g, node));
        reference.insert(key_of.back());
        live.push_back(node);
      } else if (what < 8) {  // a new key for an open node
        const std::size_t k = std::uniform_int_distribution<std::size_t>(0, live.size() - 1)(rng);
        const int node = live[k];
        const double f = small(rng), g = small(rng) * 0.5;
        reference.erase(key_of[static_cast<std::size_t>(node)]);
        key_of[static_cast<std::size_t>(node)] = KeyOf(f, g, node);
        reference.insert(key_of[static_cast<std::size_t>(node)]);
        open.Update(f, g, node);
      } else {  // the best node leaves
        const int node = open.Pop();
        ASSERT_FALSE(reference.empty());
        ASSERT_EQ(node, std::get<2>(*reference.begin())) << "round " << round << " step " << step;
        reference.erase(reference.begin());
        live.erase(std::find(live.begin(), live.end(), node));
      }
    }
    if (round == 1) continue;  // leaves nodes in the list for Clear to forget
    while (!reference.empty()) {
      ASSERT_EQ(open.Pop(), std::get<2>(*reference.begin()));
      reference.erase(reference.begin());
    }
    EXPECT_EQ(open.Pop(), -1);
  }
}

}  // namespace
}  // namespace hybrid_astar_detail
}  // namespace rteb
