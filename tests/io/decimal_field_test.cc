#include "io/decimal_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

namespace azt {
namespace detail {
namespace {

bool SameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof(double)) == 0;
}

// The number text, padded to kFastReadBytes readable bytes; `end` is the
// line end the parsers are given (as an offset into the text).
struct Field {
  std::string bytes;
  size_t end;
};

// The scalar printf %.9e path, called as FastDecimal calls it.
const char* ScalarE9(const Field& f, bool negative, double* v) {
  const char* p = f.bytes.data();
  return PrintfE9(p, p + f.end, Load8(p) ^ kAsciiZeros, negative, v);
}

#if defined(__SSE2__)
const char* VectorE9(const Field& f, bool negative, double* v) {
  const char* p = f.bytes.data();
  return PrintfE9Vector(p, p + f.end, negative, v);
}

// Both paths accept the same texts and give the same end and bits; where
// they accept, the value is strtod's.
void ExpectSamePath(const Field& f, bool negative) {
  double scalar = -1.0, vector = -2.0;
  const char* s = ScalarE9(f, negative, &scalar);
  const char* w = VectorE9(f, negative, &vector);
  const std::string shown = f.bytes.substr(0, 16);
  ASSERT_EQ(s == nullptr, w == nullptr) << "'" << shown << "' end " << f.end;
  if (s == nullptr) return;
  ASSERT_EQ(s, w) << shown;
  ASSERT_TRUE(SameBits(scalar, vector)) << shown;
  const std::string text = (negative ? "-" : "") + f.bytes.substr(0, 15);
  ASSERT_TRUE(SameBits(vector, std::strtod(text.c_str(), nullptr))) << text;
}

Field Printed(double magnitude, char after, std::mt19937_64* rng) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9e", magnitude);
  Field f{std::string(buf), 0};
  f.end = f.bytes.size();
  if ((*rng)() % 4 == 0) f.bytes[11] = 'E';
  f.bytes += after;
  f.bytes.resize(kFastReadBytes, 'z');
  return f;
}

// printf's %.9e of values over the whole range the fast paths take and
// beyond it (exponents to +-40), followed by a separator, a line end, or
// something that makes the number longer.
TEST(KvhDecimalField, PrintfLayoutVectorAndScalarAgree) {
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> mantissa(1.0, 10.0);
  std::uniform_int_distribution<int> exponent(-40, 40);
  const char afters[] = {',', ';', '\t', '\r', '\n', ' ', '0', '9', 'x', '\0'};
  long accepted = 0;
  for (int i = 0; i < 200000; ++i) {
    const double m = i % 97 == 0 ? 0.0 : mantissa(rng);
    const double value = m * std::pow(10.0, exponent(rng));
    const Field f = Printed(value, afters[i % sizeof(afters)], &rng);
    const bool negative = (rng() & 1) != 0;
    ExpectSamePath(f, negative);
    double v;
    if (VectorE9(f, negative, &v) != nullptr) ++accepted;
  }
  // Exponents -13..+31 fit |power10| <= 22 and the digits end before a
  // non-digit in 8 of the 10 afters: about 45 % of the draws.
  EXPECT_GT(accepted, 70000);
}

// One byte of a printed number replaced by any byte, or the line end
// moved into the number: both paths refuse or accept alike.
TEST(KvhDecimalField, DamagedPrintfLayoutVectorAndScalarAgree) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> mantissa(1.0, 10.0);
  std::uniform_int_distribution<int> exponent(-12, 12);
  for (int i = 0; i < 200000; ++i) {
    Field f = Printed(mantissa(rng) * std::pow(10.0, exponent(rng)), ',', &rng);
    const int kind = static_cast<int>(rng() % 3);
    if (kind == 0) {
      f.bytes[rng() % 16] = static_cast<char>(rng() & 0xFF);
    } else if (kind == 1) {
      f.end = rng() % 17;
    } else {
      // Neighbours of the characters that matter: '.', 'e', '+', '-' and
      // the digits' edges ('/', ':').
      const char near[] = {'.', ',', 'e', 'E', 'f', 'd', '+',  '-',
                           '*', '/', ':', '0', '9', ' ', 0x10, '\x80'};
      f.bytes[rng() % 16] = near[rng() % sizeof(near)];
    }
    ExpectSamePath(f, (rng() & 1) != 0);
  }
}
#endif  // __SSE2__

// FastDecimal (which takes the vector path where there is one) against
// strtod over the forms a logger writes, signs included.
TEST(KvhDecimalField, FastDecimalIsStrtodOnPrintfForms) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-15, 15);
  const char* formats[] = {"%.9e", "%+.9e", "%.9E", "%.6f", "%.2f", "%.8e"};
  for (int i = 0; i < 100000; ++i) {
    char buf[64];
    const char* format = formats[i % 6];
    std::snprintf(buf, sizeof(buf), format,
                  mantissa(rng) * std::pow(10.0, exponent(rng)));
    std::string text(buf);
    const size_t n = text.size();
    text += ",";
    text.resize(n + kFastReadBytes, 'z');
    double v = 0.0;
    const char* q = FastDecimal(text.data(), text.data() + n, &v);
    if (q == nullptr) continue;  // left to the general path
    ASSERT_EQ(q, text.data() + n) << buf;
    ASSERT_TRUE(SameBits(v, std::strtod(buf, nullptr))) << buf;
  }
}

// ParseNumber on 16- to 19-digit mantissas (beyond Clinger's 2^53, the
// 128-bit ExactDecimal path) with powers of ten from -27 to 27, written
// with a point or an exponent, and ties (mantissas of 54 and 55 bits that
// lie exactly halfway between two doubles): strtod's bits every time.
TEST(KvhDecimalField, LongMantissasAreStrtodWithTies) {
  std::mt19937_64 rng(1234);
  auto expect_strtod = [](const std::string& text) {
    std::string padded = text + ",";
    padded.resize(text.size() + kFastReadBytes, 'z');
    double v = -1.0;
    bool finite = true;
    const char* q =
        ParseNumber(padded.data(), padded.data() + text.size(), &v, &finite);
    ASSERT_EQ(q, padded.data() + text.size()) << text;
    ASSERT_TRUE(finite);
    ASSERT_TRUE(SameBits(v, std::strtod(text.c_str(), nullptr))) << text;
  };
  char buf[80];
  for (int i = 0; i < 300000; ++i) {
    const int digits = 16 + static_cast<int>(rng() % 4);
    std::uint64_t low = 1;
    for (int k = 1; k < digits; ++k) low *= 10;
    const std::uint64_t w = low + rng() % (9 * low);  // `digits` digits
    const int power10 = static_cast<int>(rng() % 55) - 27;
    const char* sign = (rng() & 1) ? "-" : "";
    if (i % 2 == 0) {
      std::snprintf(buf, sizeof(buf), "%s%llue%d", sign,
                    static_cast<unsigned long long>(w), power10);
    } else {
      // d.ddd...e(power10 + digits - 1), as printf's %e writes it
      std::string s = std::to_string(w);
      s.insert(1, ".");
      std::snprintf(buf, sizeof(buf), "%s%se%+03d", sign, s.c_str(),
                    power10 + digits - 1);
    }
    expect_strtod(buf);
  }
  // Fixed notation with leading zeros, up to 19 significant digits in
  // more than 19 digits in all (%.20f of small values), and more.
  for (int i = 0; i < 100000; ++i) {
    const double value = std::ldexp(static_cast<double>(rng() >> 11),
                                    -53 - static_cast<int>(rng() % 20));
    std::snprintf(buf, sizeof(buf), i % 2 ? "%.20f" : "%.24f", value);
    expect_strtod(buf);
  }
  // Ties: 2^53 + odd (halfway between two even neighbours' spacing of 2)
  // times 10^q, and o * 5^k * 10^-k = o * 2^-k for 55-bit o.
  for (std::uint64_t j = 0; j < 2000; ++j) {
    const std::uint64_t w = (std::uint64_t{1} << 53) + 2 * j + 1;
    for (const int q : {0, 1, 2, 3}) {
      std::snprintf(buf, sizeof(buf), "%llue%d",
                    static_cast<unsigned long long>(w), q);
      expect_strtod(buf);
    }
    const std::uint64_t o = (std::uint64_t{1} << 54) + j;
    std::uint64_t five = 1;
    for (int k = 1; k <= 3; ++k) {
      five *= 5;
      std::snprintf(buf, sizeof(buf), "%llue-%d",
                    static_cast<unsigned long long>(o * five), k);
      expect_strtod(buf);
    }
  }
}

}  // namespace
}  // namespace detail
}  // namespace azt
