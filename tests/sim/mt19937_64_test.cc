// Mt19937_64 against std::mt19937_64: the same numbers from the same seed
// sequences, across many refills of the state.
#include "sim/mt19937_64.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>

namespace azt {
namespace {

TEST(Mt19937_64, NumbersOfTheStandardEngine) {
  const std::uint32_t seeds[][6] = {{0, 0, 0, 0, 0, 0},
                                    {1234, 0, 0, 7, 1, 2},
                                    {0xffffffffu, 0xffffffffu, 3, 2, 1, 0},
                                    {42, 17, 5, 0, 4, 3}};
  for (const auto& w : seeds) {
    std::seed_seq a{w[0], w[1], w[2], w[3], w[4], w[5]};
    std::seed_seq b{w[0], w[1], w[2], w[3], w[4], w[5]};
    std::mt19937_64 standard(a);
    Mt19937_64 ours;
    ours.Seed(b);
    // 1000 refills of the 312-word state.
    int differing = 0;
    for (int i = 0; i < 312000; ++i) differing += ours() != standard();
    EXPECT_EQ(differing, 0) << "seed " << w[0];
  }
}

TEST(Mt19937_64, SeedingAgainStartsOver) {
  std::seed_seq a{1u, 2u, 3u};
  Mt19937_64 e;
  e.Seed(a);
  const std::uint64_t first = e();
  for (int i = 0; i < 1000; ++i) e();
  e.Seed(a);
  EXPECT_EQ(e(), first);
}

}  // namespace
}  // namespace azt
