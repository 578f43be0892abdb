#pragma once
// Insertion into an array kept in ascending key order. The UAV's announcement queues, the
// signal set and the obstacle book keep their entries by scenario index, so what a node sums
// or sends does not depend on the order things arrived in (docs/design.md §6).
#include <cstdint>

namespace fleet::core {

/// Moves the entries of items[0, count) whose key_of() is greater than `key` one place up and
/// returns the freed position (count when none is greater; equal keys stay in front). The
/// caller makes sure there is room for count + 1 entries, then writes the slot and counts it.
template <class T, class KeyOf>
std::uint8_t open_sorted_slot(T* items, std::uint8_t count, std::uint8_t key, KeyOf key_of) {
    std::uint8_t pos = count;
    while (pos > 0 && key_of(items[pos - 1]) > key) {
        items[pos] = items[pos - 1];
        --pos;
    }
    return pos;
}

}  // namespace fleet::core
