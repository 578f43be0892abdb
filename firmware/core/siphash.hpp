#pragma once
// SipHash-2-4 (Aumasson & Bernstein, 2012): a keyed pseudo-random function with a 128-bit
// key and a 64-bit output, the MAC behind SecOC frames (core/secoc.hpp). O(len), no
// tables, no allocation; constexpr so a test vector can be checked at compile time.
//
// Cost, counted: n bytes are floor(n/8) + 1 blocks (the last one padded and carrying
// n mod 256) of 2 SipRounds each, then 4 finalisation SipRounds. A SecOC message of a
// classic CAN frame is at most 14 bytes (2 Data ID + 8 payload + 4 freshness) = 2 blocks:
// 2 x 2 + 4 = 8 SipRounds, each 14 64-bit operations (4 add, 4 xor, 6 rotate; the two
// rotations by 32 are free register swaps on a 32-bit core).
#include <cstddef>
#include <cstdint>

namespace fleet::core {

constexpr std::size_t kSipHashKeyBytes = 16u;

/// Incremental SipHash-2-4: update() any number of times, then finish(). Lets a caller
/// hash fields from different places without first copying them into one buffer.
class SipHash24 {
public:
    /// Key bytes 0..7 and 8..15 are k0 and k1, each read little-endian (as the reference).
    constexpr explicit SipHash24(const std::uint8_t (&key)[kSipHashKeyBytes]) {
        const std::uint64_t k0 = load_le64(key);
        const std::uint64_t k1 = load_le64(key + 8);
        v0_ = k0 ^ 0x736f6d6570736575ull;  // "somepseudorandomlygeneratedbytes"
        v1_ = k1 ^ 0x646f72616e646f6dull;
        v2_ = k0 ^ 0x6c7967656e657261ull;
        v3_ = k1 ^ 0x7465646279746573ull;
    }

    /// data may be null when len == 0. O(len).
    constexpr void update(const std::uint8_t* data, std::size_t len) {
        for (std::size_t i = 0; i < len; ++i) {
            tail_ |= static_cast<std::uint64_t>(data[i]) << (8u * tail_bytes_);
            ++tail_bytes_;
            // Only len mod 256 enters the last block, so a wrapping byte counter suffices.
            length_mod256_ = static_cast<std::uint8_t>(length_mod256_ + 1u);
            if (tail_bytes_ == 8u) {
                compress(tail_);
                tail_ = 0;
                tail_bytes_ = 0;
            }
        }
    }

    /// The 64-bit tag of everything fed so far. Const: the state may be extended further.
    constexpr std::uint64_t finish() const {
        SipHash24 s = *this;
        const std::uint64_t last = s.tail_ | (static_cast<std::uint64_t>(s.length_mod256_) << 56u);
        s.compress(last);
        s.v2_ ^= 0xffu;
        for (int r = 0; r < 4; ++r) s.round();
        return s.v0_ ^ s.v1_ ^ s.v2_ ^ s.v3_;
    }

private:
    static constexpr std::uint64_t rotl(std::uint64_t x, unsigned bits) {
        return (x << bits) | (x >> (64u - bits));  // bits is 13..32, never 0
    }

    static constexpr std::uint64_t load_le64(const std::uint8_t* p) {
        std::uint64_t v = 0;
        for (unsigned i = 0; i < 8u; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8u * i);
        return v;
    }

    constexpr void round() {
        v0_ += v1_;
        v1_ = rotl(v1_, 13u);
        v1_ ^= v0_;
        v0_ = rotl(v0_, 32u);
        v2_ += v3_;
        v3_ = rotl(v3_, 16u);
        v3_ ^= v2_;
        v0_ += v3_;
        v3_ = rotl(v3_, 21u);
        v3_ ^= v0_;
        v2_ += v1_;
        v1_ = rotl(v1_, 17u);
        v1_ ^= v2_;
        v2_ = rotl(v2_, 32u);
    }

    /// One message block: the "2" of SipHash-2-4.
    constexpr void compress(std::uint64_t block) {
        v3_ ^= block;
        round();
        round();
        v0_ ^= block;
    }

    std::uint64_t v0_ = 0, v1_ = 0, v2_ = 0, v3_ = 0;
    std::uint64_t tail_ = 0;        ///< bytes of the unfinished block, little-endian
    unsigned tail_bytes_ = 0;       ///< 0..7
    std::uint8_t length_mod256_ = 0;
};

/// SipHash-2-4 of one buffer (data may be null when len == 0).
constexpr std::uint64_t siphash24(const std::uint8_t (&key)[kSipHashKeyBytes], const std::uint8_t* data,
                                  std::size_t len) {
    SipHash24 h(key);
    h.update(data, len);
    return h.finish();
}

}  // namespace fleet::core
