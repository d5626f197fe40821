// Reader of KVH 1750 binary message logs (docs/formats.md). Big-endian.
//   Format A, 36 bytes: FE 81 FF 55 | gyro x y z f32 (4-15) | accel x y z
//     f32 in g (16-27) | status u8 (28) | sequence u8 (29) | temperature
//     i16 deg C (30-31) | CRC (32-35) over bytes 0-31.
//   Format B, 40 bytes: FE 81 FF 56 | gyro (4-15) | accel (16-27) |
//     timestamp u32 in us (28-31, wraps after 2^32 us = 71.6 min) | status
//     (32) | sequence (33) | temperature (34-35) | CRC (36-39) over 0-35.
// CRC-32/MPEG-2: polynomial 0x04C11DB7, initial value 0xFFFFFFFF, no
// reflection, no final xor.
//
// The gyro fields are rates (rad/s) or delta angles (rad per sample), as
// ImuReadOptions::rotation_format says; delta angles become rates with the
// log's rate (format B: measured from the time stamps; format A: the
// nominal rate). Format A has no time stamps: t = (index + missing before)
// / nominal rate. A message with a bad CRC is rejected and counted; the
// reader resynchronises on the next header, and the lost message shows up
// as a gap of the 8-bit sequence counter (a missing sample). Format B
// resolves losses of 256 messages or more with its time stamps (given the
// nominal rate); in format A such a loss cannot be told from the counter. Bytes
// outside messages and an incomplete last message are counted, never silently
// dropped. A file without a single valid message is an InputError.
#ifndef AZT_IO_KVH_BINARY_H_
#define AZT_IO_KVH_BINARY_H_

#include <cstddef>
#include <cstdint>
#include <string>

#include "io/imu_log.h"

namespace azt {

constexpr std::size_t kKvhFormatABytes = 36;
constexpr std::size_t kKvhFormatBBytes = 40;

// CRC-32/MPEG-2 of n bytes (check value of "123456789": 0x0376E6E7).
std::uint32_t Crc32Mpeg2(const std::uint8_t* data, std::size_t n);

// Format of a message starting at data (header and CRC valid), or false.
bool IsValidKvhMessage(const std::uint8_t* data, std::size_t available,
                       ImuLogKind* kind);

ImuLog ReadKvhBinary(const std::string& path,
                     const ImuReadOptions& options = ImuReadOptions());

}  // namespace azt

#endif  // AZT_IO_KVH_BINARY_H_
