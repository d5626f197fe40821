// ForEachIndex: every index done once, the lowest index's error rethrown
// after all threads ended, and nothing run for zero items.
#include "io/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace azt {
namespace {

TEST(ForEachIndex, EveryIndexOnce) {
  for (int threads : {1, 2, 8}) {
    std::vector<int> done(1000, 0);
    ForEachIndex(
        done.size(), [&](std::size_t i) { done[i] += static_cast<int>(i) + 1; },
        threads);
    for (std::size_t i = 0; i < done.size(); ++i)
      ASSERT_EQ(done[i], static_cast<int>(i) + 1) << threads << " threads";
  }
}

TEST(ForEachIndex, NothingForNoItems) {
  int calls = 0;
  ForEachIndex(0, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ForEachIndex, TheLowestIndexsErrorAfterAllWereDone) {
  std::atomic<int> calls{0};
  try {
    ForEachIndex(100, [&](std::size_t i) {
      ++calls;
      if (i == 97 || i == 41 || i == 63)
        throw std::runtime_error("item " + std::to_string(i));
    });
    FAIL() << "no error rethrown";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "item 41");
  }
  EXPECT_EQ(calls.load(), 100);
}

}  // namespace
}  // namespace azt
