// SHA-256 (FIPS 180-4) of a file or a byte string, for the report header:
// a surveyor's file names every input with its size and digest, so that
// the result can later be tied to exactly the logs and readings it came
// from (`sha256sum FILE` prints the same digest).
#ifndef AZT_IO_SHA256_H_
#define AZT_IO_SHA256_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace azt {

// Incremental SHA-256: Update() with any number of byte runs, then
// HexDigest() once.
class Sha256 {
 public:
  // use_sha_extensions: the x86 SHA instructions where the processor has
  // them (the same digest, 5 x faster); false: portable code only.
  explicit Sha256(bool use_sha_extensions = true);
  void Update(const void* data, std::size_t size);
  // The digest as 64 lowercase hexadecimal characters. Ends the hash: call
  // it once.
  std::string HexDigest();
  // Whether this processor has the x86 SHA extensions.
  static bool ProcessorHasShaExtensions();

 private:
  // `count` 64-byte blocks at `blocks`.
  void Blocks(const std::uint8_t* blocks, std::size_t count);
  void Block(const std::uint8_t* block);

  bool sha_extensions_ = false;

  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buffer_;
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
};

std::string Sha256Hex(const std::string& bytes);

struct FileDigest {
  std::string path;
  std::uintmax_t size_bytes = 0;
  std::string sha256;  // 64 hex characters
};

// Streams the file (1 MiB at a time). Throws InputError when it cannot be
// read.
FileDigest DigestFile(const std::string& path);

}  // namespace azt

#endif  // AZT_IO_SHA256_H_
