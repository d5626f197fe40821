#include "sim/mt19937_64.h"

namespace azt {
namespace {

// The parameters of std::mt19937_64 ([rand.predef]).
constexpr std::uint64_t kMatrixA = 0xb5026f5aa96619e9ull;
constexpr std::uint64_t kUpperMask = ~std::uint64_t{0} << 31;  // w - r bits
constexpr std::uint64_t kLowerMask = ~kUpperMask;
constexpr std::uint64_t kTemperD = 0x5555555555555555ull;
constexpr std::uint64_t kTemperB = 0x71d67fffeda60000ull;
constexpr std::uint64_t kTemperC = 0xfff7eee000000000ull;

// X_{i+m-n} ^ ((upper part of X_{i-n} | lower part of X_{i+1-n}) A).
inline std::uint64_t Twist(std::uint64_t x_m, std::uint64_t upper,
                           std::uint64_t next) {
  const std::uint64_t y = (upper & kUpperMask) | (next & kLowerMask);
  return x_m ^ (y >> 1) ^ ((0 - (y & 1u)) & kMatrixA);
}

}  // namespace

void Mt19937_64::Seed(std::seed_seq& seq) {
  std::array<std::uint32_t, 2 * kWords> a;
  seq.generate(a.begin(), a.end());
  bool zero = true;
  for (std::size_t i = 0; i < kWords; ++i) {
    x_[i] = std::uint64_t{a[2 * i]} | (std::uint64_t{a[2 * i + 1]} << 32);
    zero = zero && (i == 0 ? (x_[i] & kUpperMask) == 0 : x_[i] == 0);
  }
  if (zero) x_[0] = std::uint64_t{1} << 63;
  next_ = kWords;
}

void Mt19937_64::Refill() {
  constexpr std::size_t n = kWords, m = kShift;
  for (std::size_t i = 0; i < n - m; ++i)
    x_[i] = Twist(x_[i + m], x_[i], x_[i + 1]);
  for (std::size_t i = n - m; i < n - 1; ++i)
    x_[i] = Twist(x_[i + m - n], x_[i], x_[i + 1]);
  x_[n - 1] = Twist(x_[m - 1], x_[n - 1], x_[0]);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t z = x_[i];
    z ^= (z >> 29) & kTemperD;
    z ^= (z << 17) & kTemperB;
    z ^= (z << 37) & kTemperC;
    z ^= z >> 43;
    out_[i] = z;
  }
  next_ = 0;
}

}  // namespace azt
