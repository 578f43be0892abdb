#pragma once
// Allocation counter for test binaries. Every test executable links with
// -Wl,--wrap=malloc,calloc,realloc,free (tests/CMakeLists.txt); CppUTest's own
// operator new/delete, which replace the C++ runtime's in these binaries, end in
// malloc/free, so C++ allocations are counted too. Counting is always on and
// thread-safe; a test takes the difference across the code under test.
#include <cstdint>

namespace fleet::test {

struct AllocCounts {
    std::uint64_t allocations = 0;    ///< malloc + calloc + realloc calls
    std::uint64_t deallocations = 0;  ///< free calls with a non-null pointer
};

AllocCounts alloc_counts();

/// Counts the allocations made between construction and allocations() calls.
class AllocationWindow {
public:
    AllocationWindow() : start_(alloc_counts()) {}
    std::uint64_t allocations() const { return alloc_counts().allocations - start_.allocations; }
    std::uint64_t deallocations() const { return alloc_counts().deallocations - start_.deallocations; }

private:
    AllocCounts start_;
};

}  // namespace fleet::test
