#pragma once
// Storage unit of the engine's state: one 32-bit cell holds a float or an unsigned. The
// caller owns the cells (a static array); the engine carves per-node state out of them at
// begin() (capacity-erased, ETL-style: one engine type serves any storage size).
#include <cstdint>

namespace fleet::monitor {

union Cell {
    float f;
    std::uint32_t u;
};
static_assert(sizeof(Cell) == 4, "a cell is one 32-bit word");

/// Bump allocator over caller cells, used only while planning in Engine::begin().
class CellArena {
public:
    void reset(Cell* base, std::uint32_t capacity) {
        base_ = base;
        capacity_ = capacity;
        used_ = 0;
        overflow_ = false;
    }
    /// Offset of n fresh cells. On overflow keeps counting (so the caller learns the size
    /// needed) and returns 0; check overflowed() before using any offset.
    std::uint32_t take(std::uint32_t n) {
        const std::uint32_t off = used_;
        used_ += n;
        if (used_ > capacity_ || used_ < off) overflow_ = true;
        return overflow_ ? 0 : off;
    }
    bool overflowed() const { return overflow_; }
    std::uint32_t used() const { return used_; }
    Cell* at(std::uint32_t off) const { return base_ + off; }

private:
    Cell* base_ = nullptr;
    std::uint32_t capacity_ = 0;
    std::uint32_t used_ = 0;
    bool overflow_ = false;
};

}  // namespace fleet::monitor
