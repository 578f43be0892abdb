// SecOC primitives: SipHash-2-4 against the reference vectors and against an independent
// implementation, the truncated frame MAC (layout, truncation, sensitivity to every input
// bit), constant-time verification, freshness restoration, the authenticator frame, and
// key files (good and bad).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "alloc_counter.hpp"
#include "core/secoc.hpp"
#include "core/siphash.hpp"
#include "security/key_file.hpp"

#include "CppUTest/TestHarness.h"

using namespace fleet;

namespace {

// vectors_sip64 of the reference implementation (github.com/veorq/SipHash, vectors.h):
// SipHash-2-4 under key 00 01 .. 0f of the message 00 01 .. (i-1), i = 0..63, each tag as
// its 8 bytes little-endian.
const std::uint8_t kReferenceTags[64][8] = {
    {0x31, 0x0e, 0x0e, 0xdd, 0x47, 0xdb, 0x6f, 0x72},
    {0xfd, 0x67, 0xdc, 0x93, 0xc5, 0x39, 0xf8, 0x74},
    {0x5a, 0x4f, 0xa9, 0xd9, 0x09, 0x80, 0x6c, 0x0d},
    {0x2d, 0x7e, 0xfb, 0xd7, 0x96, 0x66, 0x67, 0x85},
    {0xb7, 0x87, 0x71, 0x27, 0xe0, 0x94, 0x27, 0xcf},
    {0x8d, 0xa6, 0x99, 0xcd, 0x64, 0x55, 0x76, 0x18},
    {0xce, 0xe3, 0xfe, 0x58, 0x6e, 0x46, 0xc9, 0xcb},
    {0x37, 0xd1, 0x01, 0x8b, 0xf5, 0x00, 0x02, 0xab},
    {0x62, 0x24, 0x93, 0x9a, 0x79, 0xf5, 0xf5, 0x93},
    {0xb0, 0xe4, 0xa9, 0x0b, 0xdf, 0x82, 0x00, 0x9e},
    {0xf3, 0xb9, 0xdd, 0x94, 0xc5, 0xbb, 0x5d, 0x7a},
    {0xa7, 0xad, 0x6b, 0x22, 0x46, 0x2f, 0xb3, 0xf4},
    {0xfb, 0xe5, 0x0e, 0x86, 0xbc, 0x8f, 0x1e, 0x75},
    {0x90, 0x3d, 0x84, 0xc0, 0x27, 0x56, 0xea, 0x14},
    {0xee, 0xf2, 0x7a, 0x8e, 0x90, 0xca, 0x23, 0xf7},
    {0xe5, 0x45, 0xbe, 0x49, 0x61, 0xca, 0x29, 0xa1},
    {0xdb, 0x9b, 0xc2, 0x57, 0x7f, 0xcc, 0x2a, 0x3f},
    {0x94, 0x47, 0xbe, 0x2c, 0xf5, 0xe9, 0x9a, 0x69},
    {0x9c, 0xd3, 0x8d, 0x96, 0xf0, 0xb3, 0xc1, 0x4b},
    {0xbd, 0x61, 0x79, 0xa7, 0x1d, 0xc9, 0x6d, 0xbb},
    {0x98, 0xee, 0xa2, 0x1a, 0xf2, 0x5c, 0xd6, 0xbe},
    {0xc7, 0x67, 0x3b, 0x2e, 0xb0, 0xcb, 0xf2, 0xd0},
    {0x88, 0x3e, 0xa3, 0xe3, 0x95, 0x67, 0x53, 0x93},
    {0xc8, 0xce, 0x5c, 0xcd, 0x8c, 0x03, 0x0c, 0xa8},
    {0x94, 0xaf, 0x49, 0xf6, 0xc6, 0x50, 0xad, 0xb8},
    {0xea, 0xb8, 0x85, 0x8a, 0xde, 0x92, 0xe1, 0xbc},
    {0xf3, 0x15, 0xbb, 0x5b, 0xb8, 0x35, 0xd8, 0x17},
    {0xad, 0xcf, 0x6b, 0x07, 0x63, 0x61, 0x2e, 0x2f},
    {0xa5, 0xc9, 0x1d, 0xa7, 0xac, 0xaa, 0x4d, 0xde},
    {0x71, 0x65, 0x95, 0x87, 0x66, 0x50, 0xa2, 0xa6},
    {0x28, 0xef, 0x49, 0x5c, 0x53, 0xa3, 0x87, 0xad},
    {0x42, 0xc3, 0x41, 0xd8, 0xfa, 0x92, 0xd8, 0x32},
    {0xce, 0x7c, 0xf2, 0x72, 0x2f, 0x51, 0x27, 0x71},
    {0xe3, 0x78, 0x59, 0xf9, 0x46, 0x23, 0xf3, 0xa7},
    {0x38, 0x12, 0x05, 0xbb, 0x1a, 0xb0, 0xe0, 0x12},
    {0xae, 0x97, 0xa1, 0x0f, 0xd4, 0x34, 0xe0, 0x15},
    {0xb4, 0xa3, 0x15, 0x08, 0xbe, 0xff, 0x4d, 0x31},
    {0x81, 0x39, 0x62, 0x29, 0xf0, 0x90, 0x79, 0x02},
    {0x4d, 0x0c, 0xf4, 0x9e, 0xe5, 0xd4, 0xdc, 0xca},
    {0x5c, 0x73, 0x33, 0x6a, 0x76, 0xd8, 0xbf, 0x9a},
    {0xd0, 0xa7, 0x04, 0x53, 0x6b, 0xa9, 0x3e, 0x0e},
    {0x92, 0x59, 0x58, 0xfc, 0xd6, 0x42, 0x0c, 0xad},
    {0xa9, 0x15, 0xc2, 0x9b, 0xc8, 0x06, 0x73, 0x18},
    {0x95, 0x2b, 0x79, 0xf3, 0xbc, 0x0a, 0xa6, 0xd4},
    {0xf2, 0x1d, 0xf2, 0xe4, 0x1d, 0x45, 0x35, 0xf9},
    {0x87, 0x57, 0x75, 0x19, 0x04, 0x8f, 0x53, 0xa9},
    {0x10, 0xa5, 0x6c, 0xf5, 0xdf, 0xcd, 0x9a, 0xdb},
    {0xeb, 0x75, 0x09, 0x5c, 0xcd, 0x98, 0x6c, 0xd0},
    {0x51, 0xa9, 0xcb, 0x9e, 0xcb, 0xa3, 0x12, 0xe6},
    {0x96, 0xaf, 0xad, 0xfc, 0x2c, 0xe6, 0x66, 0xc7},
    {0x72, 0xfe, 0x52, 0x97, 0x5a, 0x43, 0x64, 0xee},
    {0x5a, 0x16, 0x45, 0xb2, 0x76, 0xd5, 0x92, 0xa1},
    {0xb2, 0x74, 0xcb, 0x8e, 0xbf, 0x87, 0x87, 0x0a},
    {0x6f, 0x9b, 0xb4, 0x20, 0x3d, 0xe7, 0xb3, 0x81},
    {0xea, 0xec, 0xb2, 0xa3, 0x0b, 0x22, 0xa8, 0x7f},
    {0x99, 0x24, 0xa4, 0x3c, 0xc1, 0x31, 0x57, 0x24},
    {0xbd, 0x83, 0x8d, 0x3a, 0xaf, 0xbf, 0x8d, 0xb7},
    {0x0b, 0x1a, 0x2a, 0x32, 0x65, 0xd5, 0x1a, 0xea},
    {0x13, 0x50, 0x79, 0xa3, 0x23, 0x1c, 0xe6, 0x60},
    {0x93, 0x2b, 0x28, 0x46, 0xe4, 0xd7, 0x06, 0x66},
    {0xe1, 0x91, 0x5f, 0x5c, 0xb1, 0xec, 0xa4, 0x6c},
    {0xf3, 0x25, 0x96, 0x5c, 0xa1, 0x6d, 0x62, 0x9f},
    {0x57, 0x5f, 0xf2, 0x8e, 0x60, 0x38, 0x1b, 0xe5},
    {0x72, 0x45, 0x06, 0xeb, 0x4c, 0x32, 0x8a, 0x95},
};

constexpr std::uint8_t kReferenceKey[16] = {0x00, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07,
                                            0x08, 0x09, 0x0a, 0x0b, 0x0c, 0x0d, 0x0e, 0x0f};

constexpr std::uint8_t kMessage15[15] = {0x00, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07,
                                         0x08, 0x09, 0x0a, 0x0b, 0x0c, 0x0d, 0x0e};

// Checked by the compiler: the empty message and the paper's worked example (Appendix A).
static_assert(core::siphash24(kReferenceKey, nullptr, 0) == 0x726fdb47dd0e0e31ull, "SipHash-2-4, empty message");
static_assert(core::siphash24(kReferenceKey, kMessage15, 15) == 0xa129ca6149be45e5ull, "SipHash-2-4, paper example");

std::uint64_t tag_from_le(const std::uint8_t (&b)[8]) {
    std::uint64_t v = 0;
    for (unsigned i = 0; i < 8u; ++i) v |= static_cast<std::uint64_t>(b[i]) << (8u * i);
    return v;
}

/// Second, independent SipHash-2-4 written from the paper in another style: the state as
/// an array, rounds as a table of rotation amounts, whole message padded into one buffer.
std::uint64_t rotl64(std::uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }

void sip_round(std::uint64_t v[4]) {
    static const int kRot[4] = {13, 16, 21, 17};
    v[0] += v[1]; v[1] = rotl64(v[1], kRot[0]); v[1] ^= v[0]; v[0] = rotl64(v[0], 32);
    v[2] += v[3]; v[3] = rotl64(v[3], kRot[1]); v[3] ^= v[2];
    v[0] += v[3]; v[3] = rotl64(v[3], kRot[2]); v[3] ^= v[0];
    v[2] += v[1]; v[1] = rotl64(v[1], kRot[3]); v[1] ^= v[2]; v[2] = rotl64(v[2], 32);
}

std::uint64_t reference_siphash24(const std::uint8_t key[16], const std::uint8_t* msg, std::size_t len) {
    std::uint64_t k[2];
    std::memcpy(k, key, 16);  // the host is little-endian, as the key convention
    std::uint64_t v[4] = {k[0] ^ 0x736f6d6570736575ull, k[1] ^ 0x646f72616e646f6dull,
                          k[0] ^ 0x6c7967656e657261ull, k[1] ^ 0x7465646279746573ull};
    std::uint8_t padded[512] = {};
    const std::size_t blocks = len / 8 + 1;
    if (len > 0) std::memcpy(padded, msg, len);
    padded[blocks * 8 - 1] = static_cast<std::uint8_t>(len & 0xFFu);
    for (std::size_t b = 0; b < blocks; ++b) {
        std::uint64_t m;
        std::memcpy(&m, padded + 8 * b, 8);
        v[3] ^= m;
        sip_round(v);
        sip_round(v);
        v[0] ^= m;
    }
    v[2] ^= 0xff;
    for (int r = 0; r < 4; ++r) sip_round(v);
    return v[0] ^ v[1] ^ v[2] ^ v[3];
}

core::SecOcKey random_key(std::mt19937_64& rng) {
    core::SecOcKey key{};
    for (auto& b : key.bytes) b = static_cast<std::uint8_t>(rng());
    return key;
}

struct Frame {
    std::uint32_t can_id = 0;
    std::uint8_t payload[8] = {};
    std::uint8_t len = 0;
    std::uint32_t freshness = 0;
};

Frame random_frame(std::mt19937_64& rng) {
    Frame f;
    f.can_id = static_cast<std::uint32_t>(rng() & 0x7FFu);
    f.len = static_cast<std::uint8_t>(rng() % 9u);
    for (auto& b : f.payload) b = static_cast<std::uint8_t>(rng());
    f.freshness = static_cast<std::uint32_t>(rng());
    return f;
}

std::uint32_t mac32(const core::SecOcKey& key, const Frame& f) {
    return core::secoc_mac(key, f.can_id, f.payload, f.len, f.freshness, 32);
}

}  // namespace

TEST_GROUP(SipHash){};

TEST(SipHash, AllSixtyFourReferenceVectors) {
    std::uint8_t msg[64];
    for (unsigned i = 0; i < 64u; ++i) msg[i] = static_cast<std::uint8_t>(i);
    for (unsigned i = 0; i < 64u; ++i) {
        const std::uint64_t expected = tag_from_le(kReferenceTags[i]);
        UNSIGNED_LONGLONGS_EQUAL_TEXT(expected, core::siphash24(kReferenceKey, msg, i), "message length");
        UNSIGNED_LONGLONGS_EQUAL(expected, reference_siphash24(kReferenceKey, msg, i));
    }
    // Spot values written out, so a corrupted table cannot pass on its own.
    UNSIGNED_LONGLONGS_EQUAL(0x726fdb47dd0e0e31ull, tag_from_le(kReferenceTags[0]));
    UNSIGNED_LONGLONGS_EQUAL(0x74f839c593dc67fdull, tag_from_le(kReferenceTags[1]));
    UNSIGNED_LONGLONGS_EQUAL(0xa129ca6149be45e5ull, tag_from_le(kReferenceTags[15]));
    UNSIGNED_LONGLONGS_EQUAL(0x958a324ceb064572ull, tag_from_le(kReferenceTags[63]));
}

TEST(SipHash, AgreesWithIndependentImplementationOnRandomInputs) {
    std::mt19937_64 rng(0x5EC0C001u);
    std::uint8_t key[16];
    std::uint8_t msg[300];
    for (int trial = 0; trial < 10000; ++trial) {
        for (auto& b : key) b = static_cast<std::uint8_t>(rng());
        const std::size_t len = static_cast<std::size_t>(rng() % 300u);  // past 256: the length byte wraps
        for (std::size_t i = 0; i < len; ++i) msg[i] = static_cast<std::uint8_t>(rng());
        UNSIGNED_LONGLONGS_EQUAL(reference_siphash24(key, msg, len), core::siphash24(key, msg, len));
    }
}

TEST(SipHash, IncrementalUpdatesEqualOneShot) {
    std::mt19937_64 rng(7u);
    std::uint8_t key[16];
    std::uint8_t msg[100];
    for (int trial = 0; trial < 2000; ++trial) {
        for (auto& b : key) b = static_cast<std::uint8_t>(rng());
        const std::size_t len = static_cast<std::size_t>(rng() % 100u);
        for (std::size_t i = 0; i < len; ++i) msg[i] = static_cast<std::uint8_t>(rng());
        core::SipHash24 h(key);
        std::size_t done = 0;
        while (done < len) {
            const std::size_t chunk = std::min<std::size_t>(len - done, static_cast<std::size_t>(rng() % 11u));
            h.update(msg + done, chunk);
            done += chunk;
        }
        UNSIGNED_LONGLONGS_EQUAL(core::siphash24(key, msg, len), h.finish());
        UNSIGNED_LONGLONGS_EQUAL(h.finish(), h.finish());  // finish() leaves the state alone
    }
}

TEST_GROUP(SecOc){};

TEST(SecOc, MacIsSipHashOfDataIdPayloadFreshnessLittleEndian) {
    const core::SecOcKey key = {{0x00, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07,
                                 0x08, 0x09, 0x0a, 0x0b, 0x0c, 0x0d, 0x0e, 0x0f}};
    const std::uint8_t payload[8] = {0xde, 0xad, 0xbe, 0xef, 0x01, 0x02, 0x03, 0x04};
    const std::uint8_t message[14] = {0x23, 0x01,  // CAN ID 0x123
                                      0xde, 0xad, 0xbe, 0xef, 0x01, 0x02, 0x03, 0x04,
                                      0x78, 0x56, 0x34, 0x12};  // freshness 0x12345678
    const std::uint64_t full = reference_siphash24(key.bytes, message, sizeof message);
    UNSIGNED_LONGS_EQUAL(static_cast<std::uint32_t>(full >> 32), core::secoc_mac(key, 0x123, payload, 8, 0x12345678u, 32));
}

TEST(SecOc, TruncationKeepsTheMostSignificantBits) {
    std::mt19937_64 rng(11u);
    for (int trial = 0; trial < 1000; ++trial) {
        const core::SecOcKey key = random_key(rng);
        const Frame f = random_frame(rng);
        std::uint8_t message[14];
        message[0] = static_cast<std::uint8_t>(f.can_id & 0xFFu);
        message[1] = static_cast<std::uint8_t>(f.can_id >> 8);
        std::memcpy(message + 2, f.payload, f.len);
        for (unsigned i = 0; i < 4u; ++i) message[2u + f.len + i] = static_cast<std::uint8_t>(f.freshness >> (8u * i));
        const std::uint64_t full = reference_siphash24(key.bytes, message, 6u + f.len);
        UNSIGNED_LONGS_EQUAL(static_cast<std::uint32_t>(full >> 40),
                             core::secoc_mac(key, f.can_id, f.payload, f.len, f.freshness, 24));
        for (std::uint8_t bits = 8; bits <= 32; ++bits) {
            const std::uint32_t mac = core::secoc_mac(key, f.can_id, f.payload, f.len, f.freshness, bits);
            UNSIGNED_LONGS_EQUAL(static_cast<std::uint32_t>(full >> (64u - bits)), mac);
            if (bits < 32) CHECK((mac >> bits) == 0u);
        }
    }
}

TEST(SecOc, MacBitsOutsideRangeAreClamped) {
    std::mt19937_64 rng(3u);
    const core::SecOcKey key = random_key(rng);
    const Frame f = random_frame(rng);
    const auto mac = [&](std::uint8_t bits) { return core::secoc_mac(key, f.can_id, f.payload, f.len, f.freshness, bits); };
    UNSIGNED_LONGS_EQUAL(mac(8), mac(0));
    UNSIGNED_LONGS_EQUAL(mac(8), mac(7));
    UNSIGNED_LONGS_EQUAL(mac(32), mac(33));
    UNSIGNED_LONGS_EQUAL(mac(32), mac(64));
}

TEST(SecOc, OneBitFlipInIdPayloadFreshnessOrKeyChangesTheMac) {
    std::mt19937_64 rng(0xF11Bu);
    for (int trial = 0; trial < 5000; ++trial) {
        const core::SecOcKey key = random_key(rng);
        const Frame f = random_frame(rng);
        const std::uint32_t mac = mac32(key, f);

        Frame g = f;
        g.can_id ^= 1u << (rng() % 16u);  // every bit of the 2-byte Data ID
        CHECK(mac32(key, g) != mac);

        if (f.len > 0) {
            g = f;
            const unsigned bit = static_cast<unsigned>(rng() % (8u * f.len));
            g.payload[bit / 8u] = static_cast<std::uint8_t>(g.payload[bit / 8u] ^ (1u << (bit % 8u)));
            CHECK(mac32(key, g) != mac);
        }

        g = f;
        g.freshness ^= 1u << (rng() % 32u);
        CHECK(mac32(key, g) != mac);

        core::SecOcKey k2 = key;
        const unsigned kbit = static_cast<unsigned>(rng() % 128u);
        k2.bytes[kbit / 8u] = static_cast<std::uint8_t>(k2.bytes[kbit / 8u] ^ (1u << (kbit % 8u)));
        CHECK(mac32(k2, f) != mac);

        if (f.len < 8) {  // one more payload byte, even a zero, is another message
            g = f;
            g.payload[g.len] = 0;
            ++g.len;
            CHECK(mac32(key, g) != mac);
        }
    }
}

TEST(SecOc, VerifyAcceptsTheMacAndRejectsAnyOther) {
    std::mt19937_64 rng(0xBADu);
    for (int trial = 0; trial < 2000; ++trial) {
        const core::SecOcKey key = random_key(rng);
        const Frame f = random_frame(rng);
        const std::uint8_t bits = static_cast<std::uint8_t>(8u + rng() % 25u);
        const std::uint32_t mac = core::secoc_mac(key, f.can_id, f.payload, f.len, f.freshness, bits);
        CHECK(core::secoc_verify(key, f.can_id, f.payload, f.len, f.freshness, bits, mac));
        for (unsigned b = 0; b < 32u; ++b) {  // inside the MAC and the bits above it
            CHECK_FALSE(core::secoc_verify(key, f.can_id, f.payload, f.len, f.freshness, bits, mac ^ (1u << b)));
        }
        // Replay: the same frame and MAC at a later tick, also one with the same low 8 bits.
        CHECK_FALSE(core::secoc_verify(key, f.can_id, f.payload, f.len, f.freshness + 1u, 32,
                                       core::secoc_mac(key, f.can_id, f.payload, f.len, f.freshness, 32)));
        CHECK_FALSE(core::secoc_verify(key, f.can_id, f.payload, f.len, f.freshness + 256u, 32,
                                       core::secoc_mac(key, f.can_id, f.payload, f.len, f.freshness, 32)));
    }
}

TEST(SecOc, VerifyFailsClosedOnBadMacBits) {
    std::mt19937_64 rng(5u);
    const core::SecOcKey key = random_key(rng);
    const Frame f = random_frame(rng);
    // secoc_mac clamps 7 to 8 and 33 to 32, but a receiver configured that way rejects.
    CHECK_FALSE(core::secoc_verify(key, f.can_id, f.payload, f.len, f.freshness, 7,
                                   core::secoc_mac(key, f.can_id, f.payload, f.len, f.freshness, 7)));
    CHECK_FALSE(core::secoc_verify(key, f.can_id, f.payload, f.len, f.freshness, 33,
                                   core::secoc_mac(key, f.can_id, f.payload, f.len, f.freshness, 33)));
}

TEST(SecOc, EmptyPayloadMayBeNull) {
    std::mt19937_64 rng(9u);
    const core::SecOcKey key = random_key(rng);
    const std::uint8_t unused = 0xAA;
    UNSIGNED_LONGS_EQUAL(core::secoc_mac(key, 0x10, &unused, 0, 42, 32), core::secoc_mac(key, 0x10, nullptr, 0, 42, 32));
    CHECK(core::secoc_verify(key, 0x10, nullptr, 0, 42, 32, core::secoc_mac(key, 0x10, nullptr, 0, 42, 32)));
}

TEST(SecOc, FreshnessRestoredFromLowEightBits) {
    const std::uint32_t locals[] = {0u, 1u, 127u, 128u, 255u, 256u, 1000u, 0x7FFFFFFFu, 0xFFFFFF80u, 0xFFFFFFFFu};
    for (std::uint32_t local : locals) {
        for (int offset = -128; offset <= 127; ++offset) {
            const std::uint32_t sent = local + static_cast<std::uint32_t>(offset);  // wraps like the tick counter
            UNSIGNED_LONGS_EQUAL(sent, core::secoc_freshness_from_low8(local, static_cast<std::uint8_t>(sent & 0xFFu)));
        }
    }
}

TEST(SecOc, AuthenticatorFrameLayout) {
    const core::SecOcAuthenticator a{0x5Au, 0x11223344u};
    std::uint8_t bytes[core::kSecOcAuthFrameBytes] = {};
    core::secoc_pack_authenticator(a, bytes);
    const std::uint8_t expected[core::kSecOcAuthFrameBytes] = {0x5A, 0x11, 0x22, 0x33, 0x44};
    MEMCMP_EQUAL(expected, bytes, sizeof expected);
    const core::SecOcAuthenticator b = core::secoc_unpack_authenticator(bytes);
    UNSIGNED_LONGS_EQUAL(a.freshness_low8, b.freshness_low8);
    UNSIGNED_LONGS_EQUAL(a.mac, b.mac);
}

TEST(SecOc, SenderAndReceiverRoundTripWithoutAllocating) {
    std::mt19937_64 rng(21u);
    const core::SecOcKey key = random_key(rng);
    Frame frames[64];
    for (auto& f : frames) f = random_frame(rng);
    const test::AllocationWindow window;
    for (auto& f : frames) {
        std::uint8_t wire[core::kSecOcAuthFrameBytes];
        core::secoc_pack_authenticator({static_cast<std::uint8_t>(f.freshness & 0xFFu), mac32(key, f)}, wire);
        const core::SecOcAuthenticator got = core::secoc_unpack_authenticator(wire);
        const std::uint32_t restored = core::secoc_freshness_from_low8(f.freshness + 3u, got.freshness_low8);
        CHECK(core::secoc_verify(key, f.can_id, f.payload, f.len, restored, core::kSecOcAuthMacBits, got.mac));
    }
    UNSIGNED_LONGLONGS_EQUAL(0u, window.allocations());
}

// --- key files ------------------------------------------------------------------------

namespace {

std::string temp_path(const char* name) { return std::string(FLEET_SECOC_TEST_DIR) + "/" + name; }

std::string write_file(const char* name, const std::string& text) {
    const std::string path = temp_path(name);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    CHECK(f != nullptr);
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
    return path;
}

core::SecOcKey sentinel_key() {
    core::SecOcKey k{};
    for (auto& b : k.bytes) b = 0xEE;
    return k;
}

/// Loads text through a file and expects failure with exactly this message after "<path>".
void expect_key_error(const char* name, const std::string& text, const std::string& expected_suffix) {
    const std::string path = write_file(name, text);
    core::SecOcKey key = sentinel_key();
    std::string error;
    CHECK_FALSE(sim::load_secoc_key(path, key, error));
    STRCMP_EQUAL((path + expected_suffix).c_str(), error.c_str());
    const core::SecOcKey untouched = sentinel_key();
    MEMCMP_EQUAL(untouched.bytes, key.bytes, sizeof key.bytes);
}

}  // namespace

TEST_GROUP(KeyFile){};

TEST(KeyFile, PlainKey) {
    const std::string path = write_file("plain.key", "000102030405060708090a0b0c0d0e0f\n");
    core::SecOcKey key = sentinel_key();
    std::string error = "stale";
    CHECK(sim::load_secoc_key(path, key, error));
    STRCMP_EQUAL("", error.c_str());
    MEMCMP_EQUAL(kReferenceKey, key.bytes, 16);
}

TEST(KeyFile, CommentsWhitespaceCaseAndCrLf) {
    const std::string path = write_file("commented.key",
                                        "# mission 7, fleet A\r\n"
                                        "\r\n"
                                        "   # indented comment: 0123 not part of the key\r\n"
                                        "\t00010203 04050607\r\n"
                                        "08090A0B  0c0D0e0F   \r\n"
                                        "# end\r\n");
    core::SecOcKey key = sentinel_key();
    std::string error;
    CHECK_TEXT(sim::load_secoc_key(path, key, error), error.c_str());
    MEMCMP_EQUAL(kReferenceKey, key.bytes, 16);
}

TEST(KeyFile, NoTrailingNewline) {
    core::SecOcKey key = sentinel_key();
    std::string error;
    CHECK(sim::parse_secoc_key("ffeeddccbbaa99887766554433221100", "inline", key, error));
    UNSIGNED_LONGS_EQUAL(0xFF, key.bytes[0]);
    UNSIGNED_LONGS_EQUAL(0x00, key.bytes[15]);
}

TEST(KeyFile, MissingFile) {
    const std::string path = temp_path("does_not_exist.key");
    std::remove(path.c_str());
    core::SecOcKey key = sentinel_key();
    std::string error;
    CHECK_FALSE(sim::load_secoc_key(path, key, error));
    STRCMP_EQUAL((path + ": cannot open key file: No such file or directory").c_str(), error.c_str());
}

TEST(KeyFile, TooShort) {
    expect_key_error("short.key", "# comment\n000102030405060708090a0b0c0d0e\n\n",
                     ":2: wrong key length: 30 hex digits, expected 32 (a 128-bit key)");
}

TEST(KeyFile, TooLong) {
    expect_key_error("long.key", "00010203 04050607\n08090a0b 0c0d0e0f\n10\n",
                     ":3: wrong key length: 34 hex digits, expected 32 (a 128-bit key)");
}

TEST(KeyFile, EmptyOrOnlyComments) {
    expect_key_error("empty.key", "", ":1: wrong key length: 0 hex digits, expected 32 (a 128-bit key)");
    expect_key_error("comments.key", "# no key yet\n# still none\n",
                     ":3: wrong key length: 0 hex digits, expected 32 (a 128-bit key)");
}

TEST(KeyFile, NonHex) {
    expect_key_error("nonhex.key", "# key\n00010203 0405g607\n08090a0b0c0d0e0f\n",
                     ":2: non-hex character 'g' at column 14 (expected 32 hex digits)");
    expect_key_error("prefix.key", "0x000102030405060708090a0b0c0d0e0f\n",
                     ":1: non-hex character 'x' at column 2 (expected 32 hex digits)");
    expect_key_error("trailing_comment.key", "000102030405060708090a0b0c0d0e0f # key\n",
                     ":1: non-hex character '#' at column 34 (expected 32 hex digits)");
    expect_key_error("binary.key", std::string("0001\x01", 5),
                     ":1: non-hex character byte 0x01 at column 5 (expected 32 hex digits)");
}
