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
      const char near[] = {'.', ',', 'e', 'E', 'f', 'd', '+', '-', '*',
                           '/', ':', '0', '9', ' ', 0x10, '\x80'};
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

}  // namespace
}  // namespace detail
}  // namespace azt
