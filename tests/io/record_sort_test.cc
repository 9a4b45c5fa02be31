// RecordSorter: the bounded-memory external sort against std::sort of the same records, in
// memory, spilled to one level of runs and merged over several levels; ties, independent
// cursors, misuse and an unwritable temporary directory.

#include "engine/io/record_sort.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace buckle::io {
namespace {

std::vector<KeyedIndex> random_records(std::size_t n, unsigned seed, int distinct_keys) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> key(0, distinct_keys - 1);
  std::vector<KeyedIndex> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = {key(rng) * 0.25 - 3.0, static_cast<int64_t>(i)};
  std::shuffle(v.begin(), v.end(), rng);
  return v;
}

std::vector<KeyedIndex> drain(const RecordSorter& s) {
  std::vector<KeyedIndex> out;
  for (RecordSorter::Cursor c = s.cursor(); c.valid(); c.next()) out.push_back(c.get());
  return out;
}

void expect_same(const std::vector<KeyedIndex>& a, const std::vector<KeyedIndex>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].key, b[i].key) << i;
    ASSERT_EQ(a[i].index, b[i].index) << i;
  }
}

struct Case {
  std::size_t n, run_records;
  int levels;  // merge_levels() expected: 0 in memory
};

TEST(RecordSorter, EqualsStdSortInMemorySpilledAndMergedOverLevels) {
  // runs = ceil(n / run_records); levels = ceil(log_64(runs)).
  const Case cases[] = {{0, 16, 0},   {1, 16, 0},     {16, 16, 1},     {1000, 1000, 1}, {999, 1000, 0},
                        {5000, 4, 2}, {16385, 4, 3},  {64 * 64 * 2, 2, 2}};
  for (const Case& c : cases) {
    const std::vector<KeyedIndex> in = random_records(c.n, static_cast<unsigned>(c.n + c.run_records), 37);
    for (SortOrder order : {SortOrder::by_key, SortOrder::by_index}) {
      RecordSorter s(order, c.run_records);
      for (const KeyedIndex& r : in) s.push(r);
      s.finish();
      EXPECT_EQ(s.size(), static_cast<int64_t>(c.n));
      EXPECT_EQ(s.merge_levels(), c.levels) << c.n << " records, runs of " << c.run_records;
      EXPECT_EQ(s.spilled(), c.levels > 0);
      std::vector<KeyedIndex> expected = in;
      std::sort(expected.begin(), expected.end(), [order](const KeyedIndex& a, const KeyedIndex& b) {
        if (order == SortOrder::by_index) return a.index < b.index;
        return a.key < b.key || (a.key == b.key && a.index < b.index);
      });
      expect_same(drain(s), expected);
    }
  }
}

TEST(RecordSorter, NegativeAndPositiveZeroAreOneKeyOrderedByIndex) {
  RecordSorter s(SortOrder::by_key, 2);  // spilled
  for (const KeyedIndex r : {KeyedIndex{0.0, 3}, KeyedIndex{-0.0, 1}, KeyedIndex{-1.0, 7}, KeyedIndex{0.0, 2},
                             KeyedIndex{-0.0, 0}})
    s.push(r);
  s.finish();
  std::vector<int64_t> order;
  for (const KeyedIndex& r : drain(s)) order.push_back(r.index);
  EXPECT_EQ(order, (std::vector<int64_t>{7, 0, 1, 2, 3}));
}

TEST(RecordSorter, CursorsAreIndependent) {
  for (std::size_t run : {std::size_t{1000}, std::size_t{8}}) {
    RecordSorter s(SortOrder::by_key, run);
    for (const KeyedIndex& r : random_records(500, 5, 1000)) s.push(r);
    s.finish();
    const std::vector<KeyedIndex> all = drain(s);
    RecordSorter::Cursor lead = s.cursor(), trail = s.cursor();
    for (int k = 0; k < 100; ++k) lead.next();
    for (std::size_t i = 0; i < all.size(); ++i, trail.next()) {
      ASSERT_TRUE(trail.valid());
      EXPECT_EQ(trail.get().index, all[i].index);
      if (i + 100 < all.size()) {
        ASSERT_TRUE(lead.valid());
        EXPECT_EQ(lead.get().index, all[i + 100].index);
        lead.next();
      }
    }
    EXPECT_FALSE(trail.valid());
    EXPECT_FALSE(lead.valid());
  }
}

TEST(RecordSorter, RefusesMisuse) {
  RecordSorter s(SortOrder::by_key);
  EXPECT_THROW(s.cursor(), std::logic_error);
  s.push({1, 0});
  s.finish();
  EXPECT_THROW(s.push({2, 1}), std::logic_error);
  EXPECT_THROW(s.finish(), std::logic_error);
}

TEST(RecordSorter, NamesTheTemporaryDirectoryItCannotUse) {
  setenv("TMPDIR", "/nonexistent-buckle-tmp", 1);
  RecordSorter s(SortOrder::by_key, 2);
  s.push({1, 0});
  try {
    s.push({2, 1});  // the second record fills the buffer: the first run goes to the file
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("temporary"), std::string::npos) << e.what();
  }
  unsetenv("TMPDIR");
  RecordSorter in_memory(SortOrder::by_key, 2);  // still fine without spilling
  in_memory.push({1, 0});
  in_memory.finish();
  EXPECT_EQ(drain(in_memory).size(), 1u);
}

}  // namespace
}  // namespace buckle::io
