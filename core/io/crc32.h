// CRC-32 (IEEE 802.3, the polynomial of zlib, PNG and gzip) of a byte string: the checksum
// our binary files carry so that a flipped byte is caught at load (model files, format 2).
#pragma once

#include <cstdint>
#include <string_view>

namespace styleerd {

// crc32("123456789") == 0xCBF43926. `previous` continues a checksum over several pieces.
uint32_t crc32(std::string_view bytes, uint32_t previous = 0);

}  // namespace styleerd
