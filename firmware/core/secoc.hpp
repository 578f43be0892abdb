#pragma once
// SecOC-style authentication of CAN frames (AUTOSAR SecOC profile, our own MAC):
// MAC = SipHash-2-4 (core/siphash.hpp) under a 128-bit key over
//     Data ID (CAN ID, 2 bytes little-endian) | payload bytes | freshness (4 bytes little-endian),
// truncated to its mac_bits (8..32) most significant bits. The freshness value is the SYNC
// tick of the frame, which every node already tracks.
//
// Authenticator layout. A protected frame is followed, in the same tick, by an
// authenticator frame (kSecOcAuthFrameBytes = 5 data bytes) under an ID paired one-to-one
// with the protected ID (the pairing lives in the DBC with the frames):
//     byte 0     freshness bits 0..7 (the receiver restores the rest from its own tick,
//                secoc_freshness_from_low8)
//     bytes 1..4 the 32-bit truncated MAC (mac_bits = 32), most significant byte first
// The MAC covers the full 32-bit freshness, not only the 8 bits sent.
//
// Threat model. The attacker can read, inject, drop, delay and replay frames on the bus,
// but does not hold the key.
//   - Forgery: without the key, a frame (new or altered ID, payload or freshness) verifies
//     only with probability 2^-mac_bits per attempt; SipHash-2-4 is a PRF for that purpose.
//     Each attempt costs a frame on the bus, so attempts are rate-limited by the bus itself.
//   - Replay: a frame recorded at tick T carries a MAC over T; replayed at tick T' != T the
//     receiver verifies against T' (restored from its own tick), which fails except with
//     2^-mac_bits - also when T' = T + k * 256 (same low 8 bits).
//   - Receivers must accept at most one frame per (ID, freshness) and only freshness equal
//     to the current tick (lockstep) or inside a short acceptance window newer than the last
//     accepted one: a copy replayed within its own tick, or a frame held back for less than
//     128 ticks, still carries a valid MAC. (secoc/secoc_port.hpp does this, per (ID,
//     freshness, E2E alive counter) so that a burst of one ID in one tick passes.)
//   - Keys: one key per mission, loaded from a key file (sim_host/security/key_file.hpp).
//     The tick restarts at 0 every mission, so a key reused across missions would make
//     last mission's frames valid again.
//   - Not covered: confidentiality (payloads are in clear), denial of service (flooding,
//     bus-off), and an attacker who has extracted the key from a node.
#include <cstdint>

#include "core/siphash.hpp"

namespace fleet::core {

struct SecOcKey {
    std::uint8_t bytes[kSipHashKeyBytes];
};

constexpr std::uint8_t kSecOcMinMacBits = 8u;
constexpr std::uint8_t kSecOcMaxMacBits = 32u;
constexpr std::uint8_t kSecOcAuthMacBits = 32u;     ///< MAC width in the authenticator frame
constexpr std::uint8_t kSecOcAuthFrameBytes = 5u;

/// Truncated MAC of one frame, right-aligned (the mac_bits most significant bits of the
/// 64-bit SipHash). mac_bits outside 8..32 is clamped into it. Only CAN ID bits 0..15 enter
/// the Data ID: enough for 11-bit IDs; 29-bit IDs would need a 4-byte Data ID.
/// payload may be null when len == 0. O(len).
constexpr std::uint32_t secoc_mac(const SecOcKey& key, std::uint32_t can_id, const std::uint8_t* payload,
                                  std::uint8_t len, std::uint32_t freshness, std::uint8_t mac_bits) {
    if (mac_bits < kSecOcMinMacBits) mac_bits = kSecOcMinMacBits;
    if (mac_bits > kSecOcMaxMacBits) mac_bits = kSecOcMaxMacBits;
    const std::uint8_t data_id[2] = {static_cast<std::uint8_t>(can_id & 0xFFu),
                                     static_cast<std::uint8_t>((can_id >> 8) & 0xFFu)};
    const std::uint8_t fresh[4] = {
        static_cast<std::uint8_t>(freshness & 0xFFu), static_cast<std::uint8_t>((freshness >> 8) & 0xFFu),
        static_cast<std::uint8_t>((freshness >> 16) & 0xFFu), static_cast<std::uint8_t>((freshness >> 24) & 0xFFu)};
    SipHash24 h(key.bytes);
    h.update(data_id, 2u);
    h.update(payload, len);
    h.update(fresh, 4u);
    return static_cast<std::uint32_t>(h.finish() >> (64u - mac_bits));
}

/// True when received_mac is the truncated MAC of the frame. The MAC is always computed in
/// full and compared without a data-dependent branch, so timing reveals nothing about how
/// many bits matched. Bits of received_mac above mac_bits, or mac_bits outside 8..32
/// (a configuration error), fail closed.
constexpr bool secoc_verify(const SecOcKey& key, std::uint32_t can_id, const std::uint8_t* payload, std::uint8_t len,
                            std::uint32_t freshness, std::uint8_t mac_bits, std::uint32_t received_mac) {
    const std::uint32_t expected = secoc_mac(key, can_id, payload, len, freshness, mac_bits);
    std::uint32_t diff = expected ^ received_mac;
    const bool bits_ok = mac_bits >= kSecOcMinMacBits && mac_bits <= kSecOcMaxMacBits;
    diff |= static_cast<std::uint32_t>(!bits_ok);
    // (diff | -diff) has its top bit set iff diff != 0.
    return ((diff | (0u - diff)) >> 31) == 0u;
}

/// The freshness nearest local_freshness (within -128..+127 ticks) whose bits 0..7 are
/// low8: the receiver's reconstruction of the tick an authenticator frame was made at.
constexpr std::uint32_t secoc_freshness_from_low8(std::uint32_t local_freshness, std::uint8_t low8) {
    const std::uint32_t ahead = static_cast<std::uint8_t>(low8 - (local_freshness & 0xFFu));  // 0..255, mod 256
    return ahead < 128u ? local_freshness + ahead : local_freshness - (256u - ahead);
}

/// The content of an authenticator frame (layout above).
struct SecOcAuthenticator {
    std::uint8_t freshness_low8 = 0;
    std::uint32_t mac = 0;  ///< secoc_mac(..., kSecOcAuthMacBits)
};

constexpr void secoc_pack_authenticator(const SecOcAuthenticator& a, std::uint8_t (&out)[kSecOcAuthFrameBytes]) {
    out[0] = a.freshness_low8;
    out[1] = static_cast<std::uint8_t>((a.mac >> 24) & 0xFFu);
    out[2] = static_cast<std::uint8_t>((a.mac >> 16) & 0xFFu);
    out[3] = static_cast<std::uint8_t>((a.mac >> 8) & 0xFFu);
    out[4] = static_cast<std::uint8_t>(a.mac & 0xFFu);
}

constexpr SecOcAuthenticator secoc_unpack_authenticator(const std::uint8_t (&in)[kSecOcAuthFrameBytes]) {
    SecOcAuthenticator a;
    a.freshness_low8 = in[0];
    a.mac = (static_cast<std::uint32_t>(in[1]) << 24) | (static_cast<std::uint32_t>(in[2]) << 16) |
            (static_cast<std::uint32_t>(in[3]) << 8) | static_cast<std::uint32_t>(in[4]);
    return a;
}

}  // namespace fleet::core
