#ifndef AZT_IO_DECIMAL_FIELD_H_
#define AZT_IO_DECIMAL_FIELD_H_

// The number fields of a KVH CSV row, parsed in place: doubles correctly
// rounded (the same bits as strtod), integers, blanks and separators.
// Implementation detail of io/kvh_csv.cc, in a header of its own so that
// the tests can hold each fast path against the general one.

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <system_error>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace azt {
namespace detail {

// Blanks around a field: spaces, and tabs unless the tab separates fields.
inline const char* SkipBlanks(const char* p, const char* e, char sep = ',') {
  while (p < e && (*p == ' ' || (*p == '\t' && sep != '\t'))) ++p;
  return p;
}

// Decimal number "[+-]digits[.digits]" with at most 19 significant digits
// and an optional exponent ("e-03"), the value being mantissa * 10^k with
// |k| <= 22: mantissa and 10^k are then exact doubles as long as the
// mantissa is below 2^53, and one IEEE multiplication or division gives the
// correctly rounded value, the same as std::from_chars (Clinger's fast
// path). Mantissas of 2^53 and more with |k| <= 27 go to ExactDecimal;
// anything else (20 significant digits or more, large exponents,
// subnormals, nan, inf) goes to std::from_chars.
constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                               1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                               1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// The value of 8 digit values 0..9 loaded little-endian (first, most
// significant digit in the low byte): neighbouring lanes are merged by
// multiply-and-shift, the lower lane (the more significant digits) scaled:
// 2-digit lanes 10 * low + high, then 4-digit lanes 100 * low + high, then
// 10000 * low + high.
inline std::uint32_t EightDigitValues(std::uint64_t y) {
  y = (y * (1 + (10ull << 8))) >> 8;
  y = ((y & 0x00FF00FF00FF00FFull) * (1 + (100ull << 16))) >> 16;
  return static_cast<std::uint32_t>(
      ((y & 0x0000FFFF0000FFFFull) * (1 + (10000ull << 32))) >> 32);
}

// The same for 8 ASCII digits (their low nibbles are the values).
inline std::uint32_t EightDigitsValue(std::uint64_t x) {
  return EightDigitValues(x & 0x0F0F0F0F0F0F0F0Full);
}

// Bytes of x that are not ASCII digits: a byte of the result is non-zero
// exactly where x has a non-digit (high nibble not 3, or low nibble above
// 9: adding 6 carries it out of the low nibble). A byte >= 0xFA may carry
// into the next byte, but only bytes before the first non-digit matter.
inline std::uint64_t NonDigitBytes(std::uint64_t x) {
  constexpr std::uint64_t kHigh = 0xF0F0F0F0F0F0F0F0ull;
  constexpr std::uint64_t kThrees = 0x3030303030303030ull;
  return ((x & kHigh) ^ kThrees) |
         (((x + 0x0606060606060606ull) & kHigh) ^ kThrees);
}

constexpr std::uint64_t kPow10Int[9] = {
    1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000};

// Appends the digits at q to *mantissa; returns the end of the digits.
// Eight bytes at a time where the line has them: a full word of digits is
// converted at once, a word with k < 8 leading digits is shifted so that
// '0' bytes precede its k digits and converted the same way.
inline const char* AccumulateDigits(const char* q, const char* e,
                                    std::uint64_t* mantissa) {
  std::uint64_t m = *mantissa;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  while (e - q >= 8) {
    std::uint64_t x;
    std::memcpy(&x, q, 8);
    const std::uint64_t non_digits = NonDigitBytes(x);
    if (non_digits == 0) {
      m = m * 100000000ull + EightDigitsValue(x);
      q += 8;
      continue;
    }
    const int k = __builtin_ctzll(non_digits) >> 3;  // leading digits
    if (k > 0) {
      const std::uint64_t shifted =
          (x << (8 * (8 - k))) | (0x3030303030303030ull >> (8 * k));
      m = m * kPow10Int[k] + EightDigitsValue(shifted);
      q += k;
    }
    *mantissa = m;
    return q;
  }
#endif
  while (q < e && static_cast<unsigned>(*q - '0') < 10u) {
    m = m * 10 + static_cast<unsigned>(*q - '0');
    ++q;
  }
  *mantissa = m;
  return q;
}

inline std::uint64_t Load8(const char* p) {
  std::uint64_t x;
  std::memcpy(&x, p, 8);
  return x;
}

// The fast path below works on y = x ^ 0x30..30, in which a digit byte is
// its value 0..9 and any other byte is 10 or more.
constexpr std::uint64_t kAsciiZeros = 0x3030303030303030ull;

// Bytes of y that are not digit values: bit 7 of a byte of the result is
// set exactly where y is 10 or more (y + 0x76 reaches 0x80, or y has bit 7
// itself). A carry out of a non-digit byte can only change higher bytes,
// so the lowest set byte is the first non-digit.
inline std::uint64_t NonDigitValueBytes(std::uint64_t y) {
  return ((y + 0x7676767676767676ull) | y) & 0x8080808080808080ull;
}

// The value of the k (1..8) leading digit values of y: shifted up, the
// bytes below them become zero digits.
inline std::uint32_t LeadingDigitValues(std::uint64_t y, int k) {
  return EightDigitValues(y << (8 * (8 - k)));
}

// Bytes a field may read beyond its start in FastDecimal (the caller
// makes sure that many are readable; they may lie past the line end).
constexpr std::ptrdiff_t kFastReadBytes = 40;

// "d.ddddddddde-dd" after the sign, the layout of printf's %.9e in which
// KVH loggers write gyro and accelerometer values, recognised and converted
// as a whole: a = the first eight bytes as values (Load8(p) ^ '0's), the
// byte after the number e or a separator. The same mantissa and power of
// ten as ParseNumber, so the same value; nullptr for any other layout.
__attribute__((always_inline)) inline const char* PrintfE9(
    const char* p, const char* e, std::uint64_t a, bool negative, double* v) {
  const std::uint64_t b = Load8(p + 8) ^ kAsciiZeros;
  // Digits at bytes 0, 2-7 of a and 0-2, 5-6 of b ('.', 'e', the sign and
  // the byte after masked to 0); then the point, the e and the sign.
  const std::uint64_t digits_a = a & 0xFFFFFFFFFFFF00FFull;
  const std::uint64_t digits_b = b & 0x00FFFF0000FFFFFFull;
  const unsigned point = static_cast<unsigned>(a >> 8) & 0xFFu;
  const unsigned exp_letter = static_cast<unsigned>(b >> 24) & 0xFFu;
  const unsigned sign = static_cast<unsigned>(b >> 32) & 0xFFu;
  const unsigned after = static_cast<unsigned>(b >> 56);
  if ((NonDigitValueBytes(digits_a) | NonDigitValueBytes(digits_b)) != 0 ||
      point != ('.' ^ 0x30) ||
      (exp_letter | 0x20) != (('e' ^ 0x30) | 0x20) ||
      (sign != ('-' ^ 0x30) && sign != ('+' ^ 0x30)) || after <= 9 ||
      p + 15 > e) {
    return nullptr;
  }
  // The ten mantissa digits: byte 0 and bytes 2-7 of a, byte 0 of b as
  // eight, then bytes 1 and 2 of b.
  const std::uint64_t eight = (digits_a & 0xFF) | (digits_a >> 8) | (b << 56);
  const std::uint64_t mantissa = std::uint64_t{EightDigitValues(eight)} * 100 +
                                 ((b >> 8) & 0xFF) * 10 + ((b >> 16) & 0xFF);
  const int exponent =
      static_cast<int>(((b >> 40) & 0xFF) * 10 + ((b >> 48) & 0xFF));
  const int power10 = (sign == ('-' ^ 0x30) ? -exponent : exponent) - 9;
  if (power10 < -22 || power10 > 22) return nullptr;
  const double m = static_cast<double>(mantissa);
  const double y = power10 < 0 ? m / kPow10[-power10] : m * kPow10[power10];
  *v = negative ? -y : y;
  return p + 15;
}

#if defined(__SSE2__)
// PrintfE9 on 16 bytes at once (SSE2, part of every x86-64): the layout
// checked by one compare of all digit positions, the digits summed with
// their weights by multiply-add of 16-bit lanes. The number is p[0..14],
// p[15] the byte after it. The same mantissa and power of ten as PrintfE9,
// so the same value, and nullptr for the same inputs.
__attribute__((always_inline)) inline const char* PrintfE9Vector(
    const char* p, const char* e, bool negative, double* v) {
  const __m128i bytes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  const __m128i d = _mm_sub_epi8(bytes, _mm_set1_epi8('0'));
  // A byte is a digit where d is 0..9 (unsigned).
  const unsigned digit_bits = static_cast<unsigned>(_mm_movemask_epi8(
      _mm_cmpeq_epi8(_mm_min_epu8(d, _mm_set1_epi8(9)), d)));
  // Digits at 0, 2-10, 13 and 14, none at 15 (the number ends at 15).
  constexpr unsigned kDigits = 0x67FDu;
  const unsigned sign = static_cast<unsigned char>(p[12]);
  if ((digit_bits & (kDigits | 0x8000u)) != kDigits || p[1] != '.' ||
      (p[11] | 0x20) != 'e' || (sign != '-' && sign != '+') || p + 15 > e) {
    return nullptr;
  }
  // 16-bit lanes: bytes 0-7 are d0 . d2 d3 d4 d5 d6 d7, bytes 8-15 are
  // d8 d9 d10 e sign x1 x2 after; pairs of lanes multiplied and added into
  // 32-bit lanes (the letters weighted 0): d0, d2d3, d4d5, d6d7 and
  // d8d9, d10, 10 x1, x2.
  const __m128i zero = _mm_setzero_si128();
  const __m128i low = _mm_madd_epi16(_mm_unpacklo_epi8(d, zero),
                                     _mm_setr_epi16(1, 0, 10, 1, 10, 1, 10, 1));
  const __m128i high = _mm_madd_epi16(_mm_unpackhi_epi8(d, zero),
                                      _mm_setr_epi16(10, 1, 1, 0, 0, 10, 1, 0));
  // Once more on the eight values (each below 100): d0d2d3, d4d5d6d7,
  // d8d9d10 and the exponent x1x2.
  const __m128i groups =
      _mm_madd_epi16(_mm_packs_epi32(low, high),
                     _mm_setr_epi16(100, 1, 100, 1, 10, 1, 1, 1));
  alignas(16) std::uint32_t g[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(g), groups);
  const std::uint64_t mantissa =
      std::uint64_t{g[0]} * 10000000u + std::uint64_t{g[1]} * 1000u + g[2];
  const int exponent = static_cast<int>(g[3]);
  const int power10 = (sign == '-' ? -exponent : exponent) - 9;
  if (power10 < -22 || power10 > 22) return nullptr;
  const double m = static_cast<double>(mantissa);
  const double y = power10 < 0 ? m / kPow10[-power10] : m * kPow10[power10];
  *v = negative ? -y : y;
  return p + 15;
}
#endif

// The common decimal "[+-]I.F[e[+-]XX]" with 1 to 7 integer digits I, 15
// significant digits at most, and a signed two-digit exponent, converted
// without a loop (a logger writes every row of a column alike, so the
// branches are predicted): the point is taken out of the first word (its
// integer digits, then the bytes after the point shifted down by one), so
// that "-1.320000000e-03" is two conversions of up to eight digits, then
// Clinger's fast path as in ParseNumber (the same mantissa, below 10^15 <
// 2^53, and power of ten: the same value). nullptr for anything else,
// which ParseNumber then reads: other forms, more digits, a number that
// would end after e (the bytes up to p + kFastReadBytes must be readable).
__attribute__((always_inline)) inline const char* FastDecimal(const char* p,
                                                              const char* e,
                                                              double* v) {
  const char c0 = *p;
  const bool negative = c0 == '-';
  p += (c0 == '-') | (c0 == '+');
#if defined(__SSE2__)
  if (const char* q = PrintfE9Vector(p, e, negative, v)) return q;
  const std::uint64_t a = Load8(p) ^ kAsciiZeros;
#else
  const std::uint64_t a = Load8(p) ^ kAsciiZeros;
  if (const char* q = PrintfE9(p, e, a, negative, v)) return q;
#endif
  const std::uint64_t non_digits_a = NonDigitValueBytes(a);
  if (non_digits_a == 0) return nullptr;  // 8 or more integer digits
  const int n_int = __builtin_ctzll(non_digits_a) >> 3;
  if (n_int == 0 || p[n_int] != '.') return nullptr;
  const std::uint64_t int_bytes = (std::uint64_t{1} << (8 * n_int)) - 1;
  const std::uint64_t w =
      (a & int_bytes) | ((Load8(p + 1) ^ kAsciiZeros) & ~int_bytes);
  const std::uint64_t non_digits_w = NonDigitValueBytes(w);
  std::uint64_t mantissa;
  int n_digits;
  if (non_digits_w != 0) {
    n_digits = __builtin_ctzll(non_digits_w) >> 3;  // >= n_int
    mantissa = LeadingDigitValues(w, n_digits);
  } else {
    const std::uint64_t x = Load8(p + 9) ^ kAsciiZeros;
    const std::uint64_t non_digits_x = NonDigitValueBytes(x);
    if (non_digits_x == 0) return nullptr;  // 16 or more digits
    const int k = __builtin_ctzll(non_digits_x) >> 3;
    mantissa = EightDigitValues(w);
    if (k > 0) mantissa = mantissa * kPow10Int[k] + LeadingDigitValues(x, k);
    n_digits = 8 + k;
  }
  const char* q = p + n_digits + 1;
  int power10 = n_int - n_digits;
  if ((*q | 0x20) == 'e') {
    // "e-03" as printf writes it: a sign and exactly two digits (others
    // go to ParseNumber). In z = the bytes after the sign as values, bytes
    // 0 and 1 must be digits and byte 2 not.
    const std::uint64_t y = Load8(q);
    const unsigned sign = static_cast<unsigned>(y >> 8) & 0xFFu;
    const std::uint64_t z = (y >> 16) ^ kAsciiZeros;
    if ((sign != '-' && sign != '+') ||
        (NonDigitValueBytes(z) & 0x808080u) != 0x800000u) {
      return nullptr;
    }
    const int exponent =
        static_cast<int>(10 * (z & 0xFFu) + ((z >> 8) & 0xFFu));
    power10 += sign == '-' ? -exponent : exponent;
    q += 4;
  }
  if (q > e || power10 < -22 || power10 > 22) return nullptr;
  const double m = static_cast<double>(mantissa);
  const double y = power10 < 0 ? m / kPow10[-power10] : m * kPow10[power10];
  *v = negative ? -y : y;
  return q;
}

#if defined(__SIZEOF_INT128__)
// 5^0 .. 5^27, the powers of five below 2^63.
constexpr std::uint64_t kPow5[28] = {
    1ull,
    5ull,
    25ull,
    125ull,
    625ull,
    3125ull,
    15625ull,
    78125ull,
    390625ull,
    1953125ull,
    9765625ull,
    48828125ull,
    244140625ull,
    1220703125ull,
    6103515625ull,
    30517578125ull,
    152587890625ull,
    762939453125ull,
    3814697265625ull,
    19073486328125ull,
    95367431640625ull,
    476837158203125ull,
    2384185791015625ull,
    11920928955078125ull,
    59604644775390625ull,
    298023223876953125ull,
    1490116119384765625ull,
    7450580596923828125ull};

// 2^k as a double, for a normal result (-1022 <= k <= 1023).
inline double PowerOfTwo(int k) {
  const std::uint64_t bits = static_cast<std::uint64_t>(k + 1023) << 52;
  double d;
  std::memcpy(&d, &bits, sizeof(d));
  return d;
}

// mantissa * 10^power10 correctly rounded (to nearest, ties to even, as
// strtod) for any mantissa of 64 bits and |power10| <= 27: the 17-digit
// mantissas of "%.16e" or "%.17g" (as Python and pandas write doubles),
// beyond Clinger's 2^53. With 10^q = 5^q 2^q, the value is x 2^e2 where
// x is the exact product mantissa * 5^q (q >= 0) or the 128-bit quotient
// of the mantissa shifted to the top of 128 bits by 5^-q, its remainder
// kept as a sticky bit (q < 0: the quotient has 65 bits or more, as
// 5^27 < 2^63). x is rounded once to 53 bits; the result is a normal
// double (|power10| <= 27: 2^-154 < 2^e2 < 2^101), so the scaling by a
// power of two is exact.
inline double ExactDecimal(std::uint64_t mantissa, int power10) {
  __extension__ typedef unsigned __int128 U128;
  if (mantissa == 0) return 0.0;
  U128 x;
  int e2;
  bool sticky = false;
  if (power10 >= 0) {
    x = static_cast<U128>(mantissa) * kPow5[power10];
    e2 = power10;
  } else {
    const int lz = __builtin_clzll(mantissa);
    const U128 n = static_cast<U128>(mantissa << lz) << 64;
    const std::uint64_t d = kPow5[-power10];
    x = n / d;
    sticky = n - x * d != 0;
    e2 = power10 - 64 - lz;
  }
  const std::uint64_t x_high = static_cast<std::uint64_t>(x >> 64);
  const std::uint64_t x_low = static_cast<std::uint64_t>(x);
  const int bits = x_high != 0 ? 128 - __builtin_clzll(x_high)
                               : 64 - __builtin_clzll(x_low);
  if (bits <= 53) {
    return static_cast<double>(x_low) * PowerOfTwo(e2);
  }
  // 54 bits kept: 53 and the rounding bit; the bits below are sticky.
  const int shift = bits - 54;
  std::uint64_t m = static_cast<std::uint64_t>(x >> shift);
  sticky = sticky || (x & ((static_cast<U128>(1) << shift) - 1)) != 0;
  const bool round_bit = (m & 1) != 0;
  m >>= 1;
  if (round_bit && (sticky || (m & 1) != 0)) ++m;  // 2^53 is exact too
  return static_cast<double>(m) * PowerOfTwo(e2 + shift + 1);
}
#endif

// Returns the end of the number, or nullptr when there is none; *finite is
// false for nan and inf (only the general path can produce them).
__attribute__((always_inline)) inline const char* ParseNumber(const char* p,
                                                              const char* e,
                                                              double* v,
                                                              bool* finite) {
  const char* const start = p;
  bool negative = false;
  if (p < e && (*p == '-' || *p == '+')) {
    negative = *p == '-';
    ++p;
  }
  std::uint64_t mantissa = 0;
  int digits = 0;
  int decimals = 0;
  const char* q = AccumulateDigits(p, e, &mantissa);
  digits = static_cast<int>(q - p);
  if (q < e && *q == '.') {
    const char* f = ++q;
    q = AccumulateDigits(q, e, &mantissa);
    decimals = static_cast<int>(q - f);
    digits += decimals;
  }
  // Power of ten of the mantissa's last digit: -decimals, plus the
  // exponent where there is one ("-1.320000000e-03": 1320000000 * 10^-12).
  int power10 = -decimals;
  if (q < e && (*q == 'e' || *q == 'E')) {
    const char* x = q + 1;
    bool negative_exponent = false;
    if (x < e && (*x == '-' || *x == '+')) {
      negative_exponent = *x == '-';
      ++x;
    }
    const char* const exponent_digits = x;
    int exponent = 0;
    while (x < e && static_cast<unsigned>(*x - '0') < 10u &&
           x - exponent_digits < 4) {
      exponent = exponent * 10 + (*x - '0');
      ++x;
    }
    const bool more_digits = x < e && static_cast<unsigned>(*x - '0') < 10u;
    if (x == exponent_digits || more_digits) {
      power10 = 1000;  // no exponent digits, or very many: general path
    } else {
      power10 += negative_exponent ? -exponent : exponent;
      q = x;
    }
  }
  // Clinger's fast path: mantissa below 2^53 and |power10| <= 22 make both
  // factors exact doubles, and one IEEE multiplication or division rounds
  // the exact value correctly, as strtod and std::from_chars do.
  if (digits > 0 && digits <= 19 && power10 >= -22 && power10 <= 22 &&
      mantissa < (std::uint64_t{1} << 53)) {
    const double m = static_cast<double>(mantissa);
    const double x =
        power10 < 0 ? m / kPow10[-power10] : m * kPow10[power10];
    *v = negative ? -x : x;
    return q;
  }
#if defined(__SIZEOF_INT128__)
  // Up to 19 significant digits (the mantissa exact in 64 bits) beyond
  // 2^53; leading zeros ("0.00123...", as %.20f writes) do not count.
  int significant = digits;
  if (digits > 19) {
    for (const char* z = p; z < q && (*z == '0' || *z == '.'); ++z) {
      significant -= *z == '0';
    }
  }
  if (digits > 0 && significant <= 19 && power10 >= -27 && power10 <= 27) {
    const double x = ExactDecimal(mantissa, power10);
    *v = negative ? -x : x;
    return q;
  }
#endif
  // General case.
  const char* s = start;
  if (s < e && *s == '+') ++s;
  const auto r = std::from_chars(s, e, *v);
  if (r.ec != std::errc()) return nullptr;
  *finite = std::isfinite(*v);
  return r.ptr;
}

// A double field: optional blanks around the number, then the separator
// or the end of the line. nullptr when it is not one.
// readable_end: the end of the bytes that may be read (past the line end).
__attribute__((always_inline)) inline const char* ParseDoubleField(
    const char* p, const char* e, const char* readable_end, double* v,
    bool* finite, char sep) {
  if (readable_end - p >= kFastReadBytes) {
    const char* q = FastDecimal(p, e, v);
    if (q != nullptr && (q == e || *q == sep)) return q;
  }
  if (p < e && (*p == ' ' || *p == '\t')) p = SkipBlanks(p, e, sep);
  const char* q = ParseNumber(p, e, v, finite);
  if (q == nullptr) return nullptr;
  if (q < e && (*q == ' ' || *q == '\t')) q = SkipBlanks(q, e, sep);
  return (q == e || *q == sep) ? q : nullptr;
}

// A non-negative integer field (decimal, or hex with 0x), blanks allowed
// around it; nullptr when it is not one.
__attribute__((always_inline)) inline const char* ParseIntField(
    const char* p, const char* e, const char* readable_end, long* v,
    char sep) {
  if (readable_end - p >= 8) {
    // 1 to 7 digits and the separator or the line end: one conversion.
    const std::uint64_t y = Load8(p) ^ kAsciiZeros;
    const int k = __builtin_ctzll(NonDigitValueBytes(y) | (1ull << 63)) >> 3;
    if (k > 0 && k < 8 && p + k <= e && (p + k == e || p[k] == sep)) {
      *v = static_cast<long>(LeadingDigitValues(y, k));
      return p + k;
    }
  }
  p = SkipBlanks(p, e, sep);
  const char* q = p;
  if (e - q > 2 && q[0] == '0' && (q[1] == 'x' || q[1] == 'X')) {
    const auto r = std::from_chars(q + 2, e, *v, 16);
    if (r.ec != std::errc()) return nullptr;
    q = r.ptr;
  } else {
    long x = 0;
    while (q < e && static_cast<unsigned>(*q - '0') < 10u && q - p < 12) {
      x = x * 10 + (*q - '0');
      ++q;
    }
    if (q == p) return nullptr;
    *v = x;
  }
  q = SkipBlanks(q, e, sep);
  return (q == e || *q == sep) ? q : nullptr;
}

inline const char* FieldEnd(const char* p, const char* e, char sep) {
  const void* c = std::memchr(p, sep, static_cast<size_t>(e - p));
  return c ? static_cast<const char*>(c) : e;
}

}  // namespace detail
}  // namespace azt

#endif  // AZT_IO_DECIMAL_FIELD_H_
