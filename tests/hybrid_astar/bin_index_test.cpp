// The hybrid A* search's bin index (a private header of rteb::hybrid_astar): records in the
// dense extent and outside it, resets, and the hashed fallback for extents too big to be dense.
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <tuple>

#include <gtest/gtest.h>

#include "search_buffers.hpp"

namespace rteb {
namespace hybrid_astar_detail {
namespace {

using Key = std::tuple<std::int64_t, std::int64_t, int>;

// Inserts random keys (inside and around the extent [-5, 15) x [3, 11) x [0, 8)) and checks every
// record against a std::map: the same bins are new, the same records come back, records do not
// alias one another.
void ExpectLikeAMap(BinIndex* index, int rounds) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> ux(-9, 18), uy(0, 14), ut(0, 7);
  for (int round = 0; round < rounds; ++round) {
    index->Reset(-5, 3, 20, 8, 8);
    std::map<Key, std::int32_t> reference;
    for (int k = 0; k < 3000; ++k) {
      const Key key{ux(rng), uy(rng), ut(rng)};
      const BinRecord* seen = index->Find(std::get<0>(key), std::get<1>(key), std::get<2>(key));
      ASSERT_EQ(seen == nullptr, reference.count(key) == 0) << "round " << round << " key " << k;
      if (seen == nullptr && k % 3 == 0) continue;  // looked at, never inserted: must stay new
      bool inserted = false;
      BinRecord* r = index->FindOrInsert(std::get<0>(key), std::get<1>(key), std::get<2>(key), &inserted);
      const auto it = reference.find(key);
      ASSERT_EQ(inserted, it == reference.end()) << "round " << round << " key " << k;
      if (inserted) {
        EXPECT_EQ(r->node, -1);
        EXPECT_EQ(r->g, std::numeric_limits<double>::infinity());
        EXPECT_EQ(index->Find(std::get<0>(key), std::get<1>(key), std::get<2>(key)), r);
        r->node = k;
        r->g = 0.5 * k;
        reference[key] = k;
      } else {
        EXPECT_EQ(r->node, it->second);
        EXPECT_EQ(r->g, 0.5 * it->second);
      }
    }
  }
}

TEST(BinIndex, DenseAndOutsideKeysBehaveLikeAMap) {
  BinIndex index;
  ExpectLikeAMap(&index, 3);
  EXPECT_TRUE(index.IsDense(-5, 3));
  EXPECT_TRUE(index.IsDense(14, 10));
  EXPECT_FALSE(index.IsDense(15, 10));
  EXPECT_FALSE(index.IsDense(-6, 3));
  EXPECT_FALSE(index.IsDense(0, 11));
}

TEST(BinIndex, ExtentsBeyondTheDenseLimitAreHashed) {
  BinIndex index(/*max_dense_bins=*/100);  // the 20 x 8 x 8 extent does not fit
  ExpectLikeAMap(&index, 3);
  EXPECT_FALSE(index.IsDense(0, 5));
}

TEST(BinIndex, ResetForgetsEveryRecordAndMayMoveTheExtent) {
  BinIndex index;
  index.Reset(0, 0, 4, 4, 4);
  bool inserted = false;
  index.FindOrInsert(1, 2, 3, &inserted)->node = 5;
  index.FindOrInsert(40, 2, 3, &inserted)->node = 6;  // hashed
  index.Reset(0, 0, 4, 4, 4);
  EXPECT_EQ(index.FindOrInsert(1, 2, 3, &inserted)->node, -1);
  EXPECT_TRUE(inserted);
  EXPECT_EQ(index.FindOrInsert(40, 2, 3, &inserted)->node, -1);
  EXPECT_TRUE(inserted);
  // A moved extent of the same size reuses the array: old records must not show through.
  index.FindOrInsert(1, 2, 3, &inserted)->node = 7;
  index.Reset(-1, -2, 4, 4, 4);
  EXPECT_TRUE(index.IsDense(-1, -2));
  EXPECT_EQ(index.FindOrInsert(0, 0, 3, &inserted)->node, -1);
  EXPECT_TRUE(inserted);
  // A larger extent grows the array.
  index.Reset(0, 0, 50, 50, 72);
  EXPECT_TRUE(index.IsDense(49, 49));
  BinRecord* r = index.FindOrInsert(49, 49, 71, &inserted);
  EXPECT_TRUE(inserted);
  r->g = -std::numeric_limits<double>::infinity();  // closed, as the search marks it
  EXPECT_EQ(index.FindOrInsert(49, 49, 71, &inserted)->g, -std::numeric_limits<double>::infinity());
  EXPECT_FALSE(inserted);
  EXPECT_EQ(index.Find(49, 49, 70), nullptr);  // its neighbour in the same cell
}

TEST(BinIndex, IsUsableBeforeTheFirstReset) {
  BinIndex index;
  EXPECT_EQ(index.Find(3, 4, 0), nullptr);
  bool inserted = false;
  index.FindOrInsert(3, 4, 0, &inserted)->node = 9;
  EXPECT_TRUE(inserted);
  EXPECT_EQ(index.Find(3, 4, 0)->node, 9);
}

TEST(BinIndex, HashedRecordsSurviveTheTableGrowing) {
  BinIndex index(/*max_dense_bins=*/0);
  index.Reset(0, 0, 10, 10, 10);
  bool inserted = false;
  for (int k = 0; k < 5000; ++k) index.FindOrInsert(k, -k, k % 10, &inserted)->node = k;
  for (int k = 0; k < 5000; ++k) {
    ASSERT_NE(index.Find(k, -k, k % 10), nullptr);
    EXPECT_EQ(index.Find(k, -k, k % 10)->node, k);
    EXPECT_EQ(index.FindOrInsert(k, -k, k % 10, &inserted)->node, k);
    EXPECT_FALSE(inserted);
  }
  EXPECT_EQ(index.Find(1, 1, 1), nullptr);
}

}  // namespace
}  // namespace hybrid_astar_detail
}  // namespace rteb
