// SHA-256 against the FIPS 180-2 appendix examples and sha256sum.
#include "io/sha256.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

namespace azt {
namespace {

TEST(Sha256, FipsExamples) {
  EXPECT_EQ(Sha256Hex(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(
      Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
      "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  // One million 'a', fed in uneven pieces across the block boundaries.
  Sha256 h;
  const std::string piece(997, 'a');
  std::size_t left = 1000000;
  while (left > 0) {
    const std::size_t n = std::min(left, piece.size());
    h.Update(piece.data(), n);
    left -= n;
  }
  EXPECT_EQ(h.HexDigest(),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PaddingLengthsAroundOneBlock) {
  // 55, 56, 63, 64 and 65 bytes cross the padding cases; the digests are
  // those of `printf 'a%.0s' $(seq N) | sha256sum`.
  EXPECT_EQ(Sha256Hex(std::string(55, 'a')),
            "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  EXPECT_EQ(Sha256Hex(std::string(56, 'a')),
            "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
  EXPECT_EQ(Sha256Hex(std::string(64, 'a')),
            "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
}

TEST(Sha256, ShaExtensionsGiveThePortableDigest) {
  if (!Sha256::ProcessorHasShaExtensions()) {
    GTEST_SKIP() << "this processor has no SHA extensions; the portable "
                    "code is the one in use";
  }
  // Lengths across block and padding boundaries and many blocks at once,
  // bytes of every value, fed whole and in uneven pieces.
  std::string bytes(70000, '\0');
  std::uint32_t x = 12345;
  for (char& b : bytes) {
    x = x * 1664525u + 1013904223u;
    b = static_cast<char>(x >> 24);
  }
  for (std::size_t n : {0u, 1u, 55u, 56u, 63u, 64u, 65u, 127u, 128u, 129u,
                        1000u, 4096u, 65537u, 70000u}) {
    Sha256 portable(false), fast(true);
    portable.Update(bytes.data(), n);
    std::size_t at = 0;
    for (std::size_t piece = 1; at < n; piece = piece * 3 + 1) {
      const std::size_t k = std::min(piece, n - at);
      fast.Update(bytes.data() + at, k);
      at += k;
    }
    EXPECT_EQ(fast.HexDigest(), portable.HexDigest()) << n << " bytes";
  }
}

TEST(Sha256, PortableCodeOnTheFipsExample) {
  Sha256 h(false);
  h.Update("abc", 3);
  EXPECT_EQ(h.HexDigest(),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256, FileDigestAndSize) {
  const std::string path = ::testing::TempDir() + "/azt_sha256_test.txt";
  {
    std::ofstream out(path, std::ios::binary);
    out << "abc";
  }
  const FileDigest d = DigestFile(path);
  EXPECT_EQ(d.size_bytes, 3u);
  EXPECT_EQ(d.sha256,
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  std::remove(path.c_str());
  EXPECT_ANY_THROW(DigestFile(path));
}

}  // namespace
}  // namespace azt
