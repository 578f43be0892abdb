#pragma once
// CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xorout 0xFF, no reflection), the CRC of
// AUTOSAR E2E profile 1. check("123456789") = 0x4B. Table in flash: 256 bytes.
#include <cstddef>
#include <cstdint>

namespace fleet::core {

namespace detail {
struct Crc8Table {
    std::uint8_t entry[256];
};

constexpr Crc8Table make_crc8_table() {
    Crc8Table t{};
    for (unsigned i = 0; i < 256u; ++i) {
        unsigned crc = i;
        for (int bit = 0; bit < 8; ++bit) {
            crc = ((crc & 0x80u) != 0u) ? (((crc << 1u) ^ 0x1Du) & 0xFFu) : ((crc << 1u) & 0xFFu);
        }
        t.entry[i] = static_cast<std::uint8_t>(crc);
    }
    return t;
}

inline constexpr Crc8Table kCrc8Table = make_crc8_table();
}  // namespace detail

/// Feeds bytes into a running (not yet final-xored) CRC register. O(len).
constexpr std::uint8_t crc8_sae_j1850_update(std::uint8_t reg, const std::uint8_t* data, std::size_t len) {
    for (std::size_t i = 0; i < len; ++i) {
        reg = detail::kCrc8Table.entry[static_cast<std::uint8_t>(reg ^ data[i])];
    }
    return reg;
}

constexpr std::uint8_t kCrc8Init = 0xFFu;
constexpr std::uint8_t kCrc8XorOut = 0xFFu;

/// Complete CRC-8/SAE-J1850 of a buffer.
constexpr std::uint8_t crc8_sae_j1850(const std::uint8_t* data, std::size_t len) {
    return static_cast<std::uint8_t>(crc8_sae_j1850_update(kCrc8Init, data, len) ^ kCrc8XorOut);
}

}  // namespace fleet::core
