// Writes the small input files the command-line tests of
// tests/apps/CMakeLists.txt run azt on:
//   make_test_files KIND PATH
// KIND: csv_250hz_270s (canonical CSV through KvhCsvWriter, 67 501 rows),
// csv_broken_2001 (the same with line 2001 broken), bin_a_100 (100 format-A
// messages at 1000 Hz, the CRC of message 40 flipped, message 70 left out),
// gsi16 (GSI-16 readings), tps (TPS text readings).
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "io/kvh_binary.h"
#include "io/log_writer.h"
#include "models/angle.h"

namespace {

void WriteCsv(const std::string& path, double rate_hz, double duration_s) {
  azt::KvhCsvWriter w(path, rate_hz);
  const long n = static_cast<long>(duration_s * rate_hz + 0.5) + 1;
  azt::ImuSample s;
  s.temperature_c = 31.5f;
  s.status = azt::kKvhStatusValid;
  for (long i = 0; i < n; ++i) {
    s.time_s = i / rate_hz;
    s.omega_ib_c_rad_s = Eigen::Vector3d(1e-5, -2e-5, 3e-5);
    s.f_ib_c_m_s2 = Eigen::Vector3d(0.0, 0.0, 9.80665);
    w.Write(s);
  }
  w.Commit();
}

void PutBe32(std::vector<std::uint8_t>* m, size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k)
    (*m)[at + k] = static_cast<std::uint8_t>(v >> (24 - 8 * k));
}

void PutFloat(std::vector<std::uint8_t>* m, size_t at, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  PutBe32(m, at, u);
}

std::vector<std::uint8_t> FormatA(int sequence) {
  std::vector<std::uint8_t> m(36, 0);
  m[0] = 0xFE;
  m[1] = 0x81;
  m[2] = 0xFF;
  m[3] = 0x55;
  PutFloat(&m, 4, 1e-5f);
  PutFloat(&m, 8, -2e-5f);
  PutFloat(&m, 12, 3e-5f);
  PutFloat(&m, 16, 0.0f);
  PutFloat(&m, 20, 0.0f);
  PutFloat(&m, 24, 1.0f);
  m[28] = 0x77;
  m[29] = static_cast<std::uint8_t>(sequence & 0xFF);
  m[30] = 0;
  m[31] = 35;
  PutBe32(&m, 32, azt::Crc32Mpeg2(m.data(), 32));
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: make_test_files KIND PATH\n";
    return 2;
  }
  const std::string kind = argv[1], path = argv[2];
  if (kind == "csv_250hz_270s") {
    WriteCsv(path, 250.0, 270.0);
  } else if (kind == "csv_broken_2001") {
    WriteCsv(path, 250.0, 20.0);
    std::ifstream in(path);
    std::stringstream all;
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (n == 2001)
        line = line.substr(0, line.find(',', line.find(',') + 1)) +
               ",abc,0,0,0,0,1,31.5,119";
      all << line << "\n";
    }
    in.close();
    std::ofstream(path) << all.str();
  } else if (kind == "bin_a_100") {
    std::ofstream out(path, std::ios::binary);
    for (int i = 0; i < 100; ++i) {
      if (i == 70) continue;  // one message missing
      std::vector<std::uint8_t> m = FormatA(i);
      if (i == 40) m[35] ^= 0x01;  // one CRC flipped
      out.write(reinterpret_cast<const char*>(m.data()), 36);
    }
  } else if (kind == "gsi16") {
    std::ofstream out(path);
    // Two readings per face at each of 3 times (WI 560 hhmmss).
    out << "*110001+0000000000000AC1 21.022+0000000003545100 "
           "22.022+0000000010000120 "
           "560.00+0000000000100000\n"
        << "*110002+0000000000000AC1 21.022+0000000023545130 "
           "22.022+0000000029999870 "
           "560.00+0000000000100010\n"
        << "*110003+0000000000000AC2 21.022+0000000003545200 "
           "22.022+0000000010000000 "
           "560.00+0000000000100200\n"
        << "*410004+0000000000000000 42....+0000000000000000\n";  // a code
                                                                  // block
  } else if (kind == "tps") {
    std::ofstream out(path);
    out << "# station  time_s   hz_gon      v_gon      face\n"
        << "TOP        35.20    62.56123    100.0012   1\n"
        << "TOP        41.75    262.56131   299.9990   2\n"
        << "BOTTOM     120.00   12.00000\n"
        << "BOTTOM     125.00   212.00010   300.0000   2  # face II\n"
        << "BOTTOM     130.00   12.00020    100.0000\n";
  } else {
    std::cerr << "unknown KIND " << kind << "\n";
    return 2;
  }
  return 0;
}
