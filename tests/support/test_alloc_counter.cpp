// The counter must see what the zero-allocation tests of later capabilities rely on:
// C++ new (through CppUTest's operator new), std::vector growth, and raw malloc.
#include <cstdlib>
#include <vector>

#include "CppUTest/TestHarness.h"
#include "alloc_counter.hpp"

TEST_GROUP(AllocCounter){};

TEST(AllocCounter, CountsRawMalloc) {
    fleet::test::AllocationWindow window;
    void* p = std::malloc(64);
    CHECK(p != nullptr);
    std::free(p);
    CHECK_EQUAL(1u, window.allocations());
    CHECK_EQUAL(1u, window.deallocations());
}

TEST(AllocCounter, CountsOperatorNew) {
    fleet::test::AllocationWindow window;
    int* p = new int(7);
    delete p;
    CHECK(window.allocations() >= 1u);
}

TEST(AllocCounter, CountsVectorGrowth) {
    fleet::test::AllocationWindow window;
    std::vector<int> v;
    for (int i = 0; i < 100; ++i) v.push_back(i);
    CHECK(window.allocations() >= 1u);
}

TEST(AllocCounter, QuietCodeCountsZero) {
    fleet::test::AllocationWindow window;
    int sum = 0;
    for (int i = 0; i < 1000; ++i) sum += i;
    CHECK_EQUAL(499500, sum);
    CHECK_EQUAL(0u, window.allocations());
}
