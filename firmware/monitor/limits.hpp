#pragma once
// Compile-time capacities of the SaSTL monitor (docs/design.md §7). A spec or population beyond any of
// them is rejected when it is loaded (parser, Engine::begin), never truncated.
#include <cstdint>
#include <type_traits>

// Locations per type. The firmware keeps the CAN plan's 32; a host-only build may raise it
// (bench_monitor: -DFLEET_MONITOR_MAX_PER_TYPE=8192) and index types widen to 16 bits.
#ifndef FLEET_MONITOR_MAX_PER_TYPE
#define FLEET_MONITOR_MAX_PER_TYPE 32
#endif

namespace fleet::monitor {

constexpr std::uint8_t kTypeCount = 5;             ///< uav, ugv, signal, obstacle, target
constexpr std::uint32_t kMaxPerType = FLEET_MONITOR_MAX_PER_TYPE;  ///< locations of one type (CAN plan: 32 IDs per family)
constexpr std::uint32_t kMaxSlots = kTypeCount * kMaxPerType;     ///< locations one binder can range over
constexpr std::uint16_t kMaskWords = static_cast<std::uint16_t>((kMaxSlots + 31) / 32);  ///< 32-bit words of a membership mask
/// Index of a location within its type, and of a slot within a binder's layout: 8 bits for the
/// firmware's capacities, 16 bits for wide host builds.
using SlotIndex = std::conditional_t<(kMaxSlots <= 255), std::uint8_t, std::uint16_t>;
using AgentIndex = SlotIndex;

constexpr std::uint8_t kMaxFormulas = 12;          ///< formulas in one spec
constexpr std::uint16_t kMaxNodes = 128;           ///< formula nodes in one spec (all formulas)
constexpr std::uint16_t kMaxExprOps = 512;         ///< postfix expression operations in one spec
constexpr std::uint8_t kMaxExprStack = 16;         ///< evaluation stack of one expression
constexpr std::uint8_t kMaxBinderDepth = 4;        ///< nested spatial operators (variables in scope)
constexpr std::uint8_t kMaxFormulaDepth = 32;      ///< nesting of formula nodes (bounds recursion)
constexpr std::uint8_t kMaxConstants = 32;         ///< named constants in one spec
constexpr std::uint8_t kNameLen = 24;              ///< formula/constant names incl. terminator
constexpr std::uint32_t kMaxWindowTicks = 1u << 20;  ///< kb of one temporal operator
constexpr std::uint32_t kMaxHorizonTicks = 1u << 24; ///< H of one formula
constexpr std::uint32_t kMaxInstances = 1u << 16;    ///< instances of one stream node (product of binder sizes)

static_assert(kMaxSlots <= 0xFFFFu, "slot indices are stored in at most 16 bits");
static_assert(kMaxBinderDepth <= 8, "binder depth is stored in 3 bits of headroom");
static_assert(kMaxNodes < 0xFFFFu && kMaxExprOps < 0xFFFFu, "node and op indices are 16-bit");
static_assert(kMaxHorizonTicks < 0x7FFFFFFFu, "tick arithmetic stays in 32 bits");

}  // namespace fleet::monitor
