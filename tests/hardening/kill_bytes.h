#pragma once
// The "bytes" export of test_export_kill: a 16 MiB file whose completeness can be checked exactly.
// Layout: "PCKILL01", the write's serial (8 bytes, little endian), then (size - 20) pattern bytes
// (byte i of the file is uint8_t(i * 131 + serial)), then "END!".
#include <cstdint>
#include <ostream>
#include <string>

#include "core/common/expected.h"

namespace prismcad::test {

constexpr size_t kKillBytesSize = 16u << 20;

inline Status write_kill_bytes(std::ostream& os, uint64_t serial) {
  std::string chunk = "PCKILL01";
  for (int b = 0; b < 8; ++b) chunk.push_back(char((serial >> (8 * b)) & 0xff));
  size_t pos = chunk.size();
  while (pos < kKillBytesSize - 4) {
    while (chunk.size() < (64u << 10) && pos < kKillBytesSize - 4) chunk.push_back(char(uint8_t(pos++ * 131 + serial)));
    os.write(chunk.data(), std::streamsize(chunk.size()));
    chunk.clear();
  }
  os.write("END!", 4);
  return {};
}

/// True when `bytes` is one complete file written by write_kill_bytes (any serial).
inline bool is_complete_kill_bytes(const std::string& bytes) {
  if (bytes.size() != kKillBytesSize || bytes.compare(0, 8, "PCKILL01") != 0 ||
      bytes.compare(kKillBytesSize - 4, 4, "END!") != 0)
    return false;
  uint64_t serial = 0;
  for (int b = 0; b < 8; ++b) serial |= uint64_t(uint8_t(bytes[size_t(8 + b)])) << (8 * b);
  for (size_t i = 16; i < kKillBytesSize - 4; ++i)
    if (uint8_t(bytes[i]) != uint8_t(i * 131 + serial)) return false;
  return true;
}

}  // namespace prismcad::test
