#include "io/sha256.h"

#include <cstdio>
#include <fstream>
#include <vector>

#if defined(__x86_64__) && defined(__GNUC__)
#include <cpuid.h>
#include <immintrin.h>
#endif

#include "io/errors.h"

namespace azt {
namespace {

// FIPS 180-4, 4.2.2: the first 32 bits of the fractional parts of the cube
// roots of the first 64 primes.
constexpr std::uint32_t kRound[64] = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1,
    0x923f82a4, 0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3,
    0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786,
    0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147,
    0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13,
    0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
    0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a,
    0x5b9cca4f, 0x682e6ff3, 0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208,
    0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

inline std::uint32_t RotR(std::uint32_t x, int n) {
  return (x >> n) | (x << (32 - n));
}

#if defined(__x86_64__) && defined(__GNUC__)
#define AZT_SHA256_X86 1

// The compression of `count` blocks with the SHA extensions (Intel SDM,
// SHA256RNDS2 / SHA256MSG1 / SHA256MSG2). The instructions keep the
// working variables as two vectors, lanes from low to high (F, E, B, A)
// and (H, G, D, C); each SHA256RNDS2 does two rounds and returns the new
// (F, E, B, A), the old one becoming (H, G, D, C).
__attribute__((target("sha,sse4.1,ssse3"))) void ShaExtensionBlocks(
    std::uint32_t* h, const std::uint8_t* p, std::size_t count) {
  // h[0..3] = (a, b, c, d), h[4..7] = (e, f, g, h) in lanes 0..3.
  const __m128i abcd = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h));
  const __m128i efgh = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h + 4));
  const __m128i badc = _mm_shuffle_epi32(abcd, 0xB1);
  const __m128i hgfe = _mm_shuffle_epi32(efgh, 0x1B);
  __m128i feba = _mm_alignr_epi8(badc, hgfe, 8);
  __m128i hgdc = _mm_blend_epi16(hgfe, badc, 0xF0);
  // Each 32-bit word of the message is big-endian.
  const __m128i swap =
      _mm_set_epi64x(0x0c0d0e0f08090a0bLL, 0x0405060700010203LL);
  for (; count > 0; --count, p += 64) {
    const __m128i feba_in = feba, hgdc_in = hgdc;
    __m128i w[4];  // w[g % 4]: message words 4g .. 4g + 3
    for (int g = 0; g < 16; ++g) {
      __m128i& m = w[g % 4];
      if (g < 4) {
        m = _mm_shuffle_epi8(
            _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16 * g)),
            swap);
      } else {
        // W[t] = s1(W[t-2]) + W[t-7] + s0(W[t-15]) + W[t-16]: MSG1 adds
        // s0 to W[t-16], W[t-7] is taken from words 4g-8 .. 4g-1, MSG2
        // adds s1 of the new words' predecessors.
        const __m128i& w4 = w[(g + 1) % 4];  // words 4g-12 .. 4g-9
        const __m128i& w8 = w[(g + 2) % 4];  // words 4g-8 .. 4g-5
        const __m128i& w12 = w[(g + 3) % 4];  // words 4g-4 .. 4g-1
        m = _mm_sha256msg2_epu32(
            _mm_add_epi32(_mm_sha256msg1_epu32(m, w4),
                          _mm_alignr_epi8(w12, w8, 4)),
            w12);
      }
      __m128i wk = _mm_add_epi32(
          m, _mm_loadu_si128(reinterpret_cast<const __m128i*>(kRound + 4 * g)));
      hgdc = _mm_sha256rnds2_epu32(hgdc, feba, wk);
      wk = _mm_shuffle_epi32(wk, 0x0E);
      feba = _mm_sha256rnds2_epu32(feba, hgdc, wk);
    }
    feba = _mm_add_epi32(feba, feba_in);
    hgdc = _mm_add_epi32(hgdc, hgdc_in);
  }
  const __m128i abef = _mm_shuffle_epi32(feba, 0x1B);
  const __m128i ghcd = _mm_shuffle_epi32(hgdc, 0xB1);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(h),
                   _mm_blend_epi16(abef, ghcd, 0xF0));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(h + 4),
                   _mm_alignr_epi8(ghcd, abef, 8));
}
#endif

}  // namespace

bool Sha256::ProcessorHasShaExtensions() {
#ifdef AZT_SHA256_X86
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid(1, &a, &b, &c, &d)) return false;
  const bool ssse3 = (c >> 9) & 1u, sse41 = (c >> 19) & 1u;
  if (!__get_cpuid_count(7, 0, &a, &b, &c, &d)) return false;
  const bool sha = (b >> 29) & 1u;
  return ssse3 && sse41 && sha;
#else
  return false;
#endif
}

Sha256::Sha256(bool use_sha_extensions)
    : sha_extensions_(use_sha_extensions && ProcessorHasShaExtensions()),
      // FIPS 180-4, 5.3.3: the fractional parts of the square roots of the
      // first 8 primes.
      h_{0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f,
         0x9b05688c, 0x1f83d9ab, 0x5be0cd19},
      buffer_{} {}

void Sha256::Blocks(const std::uint8_t* blocks, std::size_t count) {
#ifdef AZT_SHA256_X86
  if (sha_extensions_) {
    ShaExtensionBlocks(h_.data(), blocks, count);
    return;
  }
#endif
  for (; count > 0; --count, blocks += 64) Block(blocks);
}

void Sha256::Block(const std::uint8_t* p) {
  std::uint32_t w[64];
  for (int t = 0; t < 16; ++t) {
    w[t] = (std::uint32_t{p[4 * t]} << 24) | (std::uint32_t{p[4 * t + 1]} << 16) |
           (std::uint32_t{p[4 * t + 2]} << 8) | std::uint32_t{p[4 * t + 3]};
  }
  for (int t = 16; t < 64; ++t) {
    const std::uint32_t s0 =
        RotR(w[t - 15], 7) ^ RotR(w[t - 15], 18) ^ (w[t - 15] >> 3);
    const std::uint32_t s1 =
        RotR(w[t - 2], 17) ^ RotR(w[t - 2], 19) ^ (w[t - 2] >> 10);
    w[t] = w[t - 16] + s0 + w[t - 7] + s1;
  }
  std::uint32_t a = h_[0], b = h_[1], c = h_[2], d = h_[3];
  std::uint32_t e = h_[4], f = h_[5], g = h_[6], h = h_[7];
  for (int t = 0; t < 64; ++t) {
    const std::uint32_t big_s1 = RotR(e, 6) ^ RotR(e, 11) ^ RotR(e, 25);
    const std::uint32_t ch = (e & f) ^ (~e & g);
    const std::uint32_t t1 = h + big_s1 + ch + kRound[t] + w[t];
    const std::uint32_t big_s0 = RotR(a, 2) ^ RotR(a, 13) ^ RotR(a, 22);
    const std::uint32_t maj = (a & b) ^ (a & c) ^ (b & c);
    const std::uint32_t t2 = big_s0 + maj;
    h = g;
    g = f;
    f = e;
    e = d + t1;
    d = c;
    c = b;
    b = a;
    a = t1 + t2;
  }
  h_[0] += a;
  h_[1] += b;
  h_[2] += c;
  h_[3] += d;
  h_[4] += e;
  h_[5] += f;
  h_[6] += g;
  h_[7] += h;
}

void Sha256::Update(const void* data, std::size_t size) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  total_bytes_ += size;
  if (buffered_ > 0) {
    while (size > 0 && buffered_ < 64) {
      buffer_[buffered_++] = *p++;
      --size;
    }
    if (buffered_ < 64) return;
    Blocks(buffer_.data(), 1);
    buffered_ = 0;
  }
  const std::size_t whole = size / 64;
  Blocks(p, whole);
  p += 64 * whole;
  size -= 64 * whole;
  for (; size > 0; --size) buffer_[buffered_++] = *p++;
}

std::string Sha256::HexDigest() {
  // FIPS 180-4, 5.1.1: a one bit, zeros to 56 mod 64 bytes, the length in
  // bits as a big-endian 64-bit number.
  const std::uint64_t bits = total_bytes_ * 8;
  const std::uint8_t one = 0x80;
  Update(&one, 1);
  const std::uint8_t zero = 0;
  while (buffered_ != 56) Update(&zero, 1);
  std::uint8_t length[8];
  for (int i = 0; i < 8; ++i) {
    length[i] = static_cast<std::uint8_t>(bits >> (56 - 8 * i));
  }
  Update(length, 8);
  std::string hex;
  char buf[9];
  for (std::uint32_t v : h_) {
    std::snprintf(buf, sizeof(buf), "%08x", v);
    hex += buf;
  }
  return hex;
}

std::string Sha256Hex(const std::string& bytes) {
  Sha256 h;
  h.Update(bytes.data(), bytes.size());
  return h.HexDigest();
}

FileDigest DigestFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the file to hash it");
  FileDigest d;
  d.path = path;
  Sha256 h;
  std::vector<char> buf(1 << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const std::streamsize got = in.gcount();
    if (got <= 0) break;
    h.Update(buf.data(), static_cast<std::size_t>(got));
    d.size_bytes += static_cast<std::uintmax_t>(got);
  }
  if (in.bad()) throw InputError(path, 0, "read error while hashing the file");
  d.sha256 = h.HexDigest();
  return d;
}

}  // namespace azt
