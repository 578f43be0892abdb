#pragma once
// CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, init and xorout 0xFFFFFFFF), the
// checksum zlib and Python's binascii.crc32 compute, so the runner can check files too.
// Bitwise: a replay file is read once per run, a 1 KB table would buy nothing.
#include <cstddef>
#include <cstdint>

namespace fleet::replay {

class Crc32 {
public:
    void update(const std::uint8_t* data, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) {
            state_ ^= data[i];
            for (int b = 0; b < 8; ++b) state_ = (state_ >> 1) ^ (0xEDB88320u & (0u - (state_ & 1u)));
        }
    }
    std::uint32_t value() const { return state_ ^ 0xFFFFFFFFu; }

private:
    std::uint32_t state_ = 0xFFFFFFFFu;
};

}  // namespace fleet::replay
