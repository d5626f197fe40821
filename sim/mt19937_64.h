// The 64-bit Mersenne Twister of the C++ standard (std::mt19937_64: the
// same numbers from the same seed sequence, [rand.eng.mers]), with the
// state's 312 words twisted and tempered in one pass when they run out
// instead of one word per call: the loops run over arrays without a
// branch per number, which the compiler vectorises. The simulator's random
// streams use it; seeded output stays byte for byte that of std::mt19937_64.
#ifndef AZT_SIM_MT19937_64_H_
#define AZT_SIM_MT19937_64_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <random>

namespace azt {

class Mt19937_64 {
 public:
  static constexpr std::size_t kWords = 312;  // n
  static constexpr std::size_t kShift = 156;  // m

  // Unseeded: Seed before the first number.
  Mt19937_64() = default;
  // As std::mt19937_64::seed(seq) ([rand.eng.mers]/8): two 32-bit words of
  // seq.generate per state word, low word first; an all-zero state (the
  // upper bit of the first word included) becomes 2^63 in the first word.
  void Seed(std::seed_seq& seq);

  std::uint64_t operator()() {
    if (next_ == kWords) Refill();
    return out_[next_++];
  }

 private:
  // The next kWords state words (the recurrence of [rand.eng.mers]/4) and
  // their tempered outputs.
  void Refill();

  std::array<std::uint64_t, kWords> x_{};    // state X_{i-n} .. X_{i-1}
  std::array<std::uint64_t, kWords> out_{};  // tempered, next_ the next one
  std::size_t next_ = kWords;
};

}  // namespace azt

#endif  // AZT_SIM_MT19937_64_H_
