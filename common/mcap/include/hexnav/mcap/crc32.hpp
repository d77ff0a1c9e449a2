#pragma once

#include <cstddef>
#include <cstdint>

namespace hexnav::mcap {

// CRC-32 as MCAP uses it (IEEE 802.3, reflected polynomial 0xEDB88320, initial value and final
// xor 0xFFFFFFFF: zlib's crc32). crc32_update continues a running CRC (start from 0).
std::uint32_t crc32_update(std::uint32_t crc, const void* data, std::size_t n);
inline std::uint32_t crc32(const void* data, std::size_t n) { return crc32_update(0, data, n); }

}  // namespace hexnav::mcap
