#include "io/kvh_binary.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <vector>

#include "io/errors.h"
#include "models/imu_noise.h"
#include "tests/test_util.h"

namespace azt {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes FromHex(const std::string& hex) {
  Bytes b;
  for (size_t i = 0; i + 1 < hex.size();) {
    if (hex[i] == ' ') {
      ++i;
      continue;
    }
    b.push_back(
        static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
    i += 2;
  }
  return b;
}

void PutBe32(Bytes* m, size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k)
    (*m)[at + k] = static_cast<std::uint8_t>(v >> (24 - 8 * k));
}
void PutFloat(Bytes* m, size_t at, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  PutBe32(m, at, u);
}

Bytes Message(bool format_b, int sequence, float gyro_x,
              std::uint32_t stamp_us = 0) {
  const size_t len = format_b ? 40 : 36;
  Bytes m(len, 0);
  m[0] = 0xFE;
  m[1] = 0x81;
  m[2] = 0xFF;
  m[3] = format_b ? 0x56 : 0x55;
  PutFloat(&m, 4, gyro_x);
  PutFloat(&m, 24, 1.0f);
  size_t t = 28;
  if (format_b) {
    PutBe32(&m, 28, stamp_us);
    t = 32;
  }
  m[t] = 0x77;
  m[t + 1] = static_cast<std::uint8_t>(sequence & 0xFF);
  m[t + 2] = 0xFF;  // -5 deg C
  m[t + 3] = 0xFB;
  PutBe32(&m, len - 4, Crc32Mpeg2(m.data(), len - 4));
  return m;
}

std::string WriteBytes(const std::string& name, const Bytes& b) {
  const std::string path = test::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()),
             static_cast<std::streamsize>(b.size()));
  return path;
}

void Append(Bytes* a, const Bytes& b) {
  a->insert(a->end(), b.begin(), b.end());
}

TEST(KvhBinary, CrcCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(Crc32Mpeg2(reinterpret_cast<const std::uint8_t*>(s), 9),
            0x0376E6E7u);
}

TEST(KvhBinary, SpecTestVectorDecodesExactly) {
  const Bytes v = FromHex(
      "FE81FF55 37A96A6E 38586C1F B75BF862 BF803E78 BB650D28 3B0A37AC 77 3D "
      "0028 4BFA34D8");
  ASSERT_EQ(v.size(), 36u);
  ImuReadOptions o;
  o.nominal_rate_hz = 1000.0;
  const ImuLog log = ReadKvhBinary(WriteBytes("vector.bin", v), o);
  ASSERT_EQ(log.samples.size(), 1u);
  EXPECT_EQ(log.kind, ImuLogKind::kKvhBinaryA);
  EXPECT_EQ(log.crc_errors, 0);
  const ImuSample& s = log.samples[0];
  // The float32 values of the docs/, to their printed digits.
  EXPECT_NEAR(s.omega_ib_c_rad_s.x(), 2.0196e-5, 0.00005e-5);
  EXPECT_NEAR(s.omega_ib_c_rad_s.y(), 5.1599e-5, 0.00005e-5);
  EXPECT_NEAR(s.omega_ib_c_rad_s.z(), -1.3111e-5, 0.00005e-5);
  EXPECT_NEAR(s.f_ib_c_m_s2.x() / kStandardGravityMPerS2, -1.00191, 0.000005);
  EXPECT_NEAR(s.f_ib_c_m_s2.y() / kStandardGravityMPerS2, -0.003495, 0.0000005);
  EXPECT_NEAR(s.f_ib_c_m_s2.z() / kStandardGravityMPerS2, 0.002109, 0.0000005);
  // And exactly the big-endian float32 bits.
  EXPECT_EQ(static_cast<float>(s.omega_ib_c_rad_s.x()), 2.019593011937104e-05f);
  EXPECT_EQ(s.status, 0x77);
  EXPECT_EQ(s.sequence, 61);
  EXPECT_EQ(s.temperature_c, 40.0f);
}

TEST(KvhBinary, CrcErrorAndMissingMessage) {
  Bytes file;
  for (int i = 0; i < 100; ++i) {
    if (i == 70) continue;
    Bytes m = Message(false, i, 1e-5f);
    if (i == 40) m[10] ^= 0x10;  // corrupt a data byte
    Append(&file, m);
  }
  ImuReadOptions o;
  o.nominal_rate_hz = 100.0;
  const ImuLog log = ReadKvhBinary(WriteBytes("a.bin", file), o);
  EXPECT_EQ(log.samples.size(), 98u);
  EXPECT_EQ(log.crc_errors, 1);
  EXPECT_EQ(log.sequence_gaps, 2);
  EXPECT_EQ(log.missing_samples, 2);
  EXPECT_EQ(log.skipped_bytes, 0);
  // Times keep the slots of lost samples.
  EXPECT_DOUBLE_EQ(log.samples[40].time_s, 0.41);
  EXPECT_DOUBLE_EQ(log.samples.back().time_s, 0.99);
  EXPECT_EQ(log.samples[0].temperature_c, -5.0f);
}

TEST(KvhBinary, ResynchronisesOverGarbageAndCountsTruncatedTail) {
  Bytes file = {0x00, 0x12, 0xFE, 0x81};  // garbage before the first message
  Append(&file, Message(false, 0, 0.0f));
  Append(&file, Message(false, 1, 0.0f));
  const Bytes cut = Message(false, 2, 0.0f);
  file.insert(file.end(), cut.begin(), cut.begin() + 20);  // a torn message
  Append(&file, Message(false, 3, 0.0f));
  const Bytes last = Message(false, 4, 0.0f);
  file.insert(file.end(), last.begin(), last.begin() + 30);  // truncated end
  ImuReadOptions o;
  o.nominal_rate_hz = 100.0;
  const ImuLog log = ReadKvhBinary(WriteBytes("r.bin", file), o);
  EXPECT_EQ(log.samples.size(), 3u);
  EXPECT_EQ(log.crc_errors, 1);  // the torn message's header
  EXPECT_EQ(log.missing_samples, 1);
  EXPECT_EQ(log.skipped_bytes, 4);
  EXPECT_EQ(log.truncated_tail_bytes, 30);
}

TEST(KvhBinary, FormatBTimestampsWrapAndDelta) {
  Bytes file;
  // 1000 Hz; the 32-bit microsecond counter wraps in the middle.
  const std::uint32_t start = 0xFFFFFFFFu - 2500;
  for (int i = 0; i < 10; ++i) {
    Append(&file, Message(true, i, 2e-6f,
                          start + static_cast<std::uint32_t>(i * 1000)));
  }
  ImuReadOptions o;
  o.rotation_format = RotationFormat::kDelta;
  const ImuLog log = ReadKvhBinary(WriteBytes("b.bin", file), o);
  ASSERT_EQ(log.samples.size(), 10u);
  EXPECT_EQ(log.kind, ImuLogKind::kKvhBinaryB);
  for (size_t i = 1; i < 10; ++i) {
    EXPECT_NEAR(log.samples[i].time_s - log.samples[i - 1].time_s, 1e-3, 1e-9)
        << i;
  }
  EXPECT_NEAR(log.measured_rate_hz, 1000.0, 1e-6);
  // 2e-6 rad per sample at 1000 Hz = 2e-3 rad/s (float32 of 2e-6).
  EXPECT_NEAR(log.samples[0].omega_ib_c_rad_s.x(), 2e-3, 1e-10);
}

// A loss of more than 256 messages wraps the 8-bit counter; format B's
// time stamps with the nominal rate tell how many were lost.
TEST(KvhBinary, FormatBLongGapResolvedByTimeStamps) {
  Bytes file;
  for (int i = 0; i < 1000; ++i) {
    if (i >= 100 && i < 400) continue;  // 300 lost: the counter says 44
    Append(&file, Message(true, i, 0.0f, static_cast<std::uint32_t>(i * 1000)));
  }
  ImuReadOptions o;
  o.nominal_rate_hz = 1000.0;
  const ImuLog log = ReadKvhBinary(WriteBytes("gap.bin", file), o);
  EXPECT_EQ(log.samples.size(), 700u);
  EXPECT_EQ(log.sequence_gaps, 1);
  EXPECT_EQ(log.missing_samples, 300);
  EXPECT_NEAR(log.measured_rate_hz, 1000.0, 1e-9);
}

TEST(KvhBinary, Errors) {
  const Bytes junk(500, 0x42);
  try {
    ReadKvhBinary(WriteBytes("junk.bin", junk));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("no valid KVH message"), std::string::npos)
        << e.what();
  }
  Bytes a = Message(false, 0, 0.0f);
  try {
    ReadKvhBinary(WriteBytes("a.bin", a));  // format A without a rate
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("no time stamps"), std::string::npos)
        << e.what();
  }
  ImuReadOptions o;
  o.require_time = false;
  EXPECT_TRUE(
      std::isnan(ReadKvhBinary(WriteBytes("a.bin", a), o).samples[0].time_s));
}

}  // namespace
}  // namespace azt
