// core::open_sorted_slot, the insertion the UAV's announcement queues, the signal set and the
// obstacle book share: every arrival order of the same keys gives the same sorted array
// (against std::sort), equal keys keep their arrival order, and the three users stay sorted.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "core/sorted_insert.hpp"
#include "coverage/signal_set.hpp"
#include "nodes/obstacle_book.hpp"

#include "CppUTest/TestHarness.h"

namespace {
struct Item {
    std::uint8_t key;
    int arrival;
};

std::vector<Item> insert_all(const std::vector<std::uint8_t>& keys) {
    std::array<Item, 16> items{};
    std::uint8_t n = 0;
    for (std::size_t i = 0; i < keys.size(); ++i) {
        items[fleet::core::open_sorted_slot(items.data(), n, keys[i], [](const Item& e) { return e.key; })] = Item{keys[i], static_cast<int>(i)};
        ++n;
    }
    return {items.begin(), items.begin() + n};
}
}  // namespace

TEST_GROUP(SortedInsert){};

TEST(SortedInsert, EveryArrivalOrderGivesTheSortedArray) {
    std::vector<std::uint8_t> keys = {3, 0, 7, 1, 5};
    std::vector<std::uint8_t> want = keys;
    std::sort(want.begin(), want.end());
    std::sort(keys.begin(), keys.end());
    int orders = 0;
    do {
        const std::vector<Item> got = insert_all(keys);
        LONGS_EQUAL(want.size(), got.size());
        for (std::size_t i = 0; i < want.size(); ++i) UNSIGNED_LONGS_EQUAL(want[i], got[i].key);
        ++orders;
    } while (std::next_permutation(keys.begin(), keys.end()));
    LONGS_EQUAL(120, orders);
}

TEST(SortedInsert, EqualKeysKeepTheirArrivalOrder) {
    const std::vector<Item> got = insert_all({4, 2, 4, 2, 9, 4});
    const int want_arrival[] = {1, 3, 0, 2, 5, 4};
    for (std::size_t i = 0; i < got.size(); ++i) LONGS_EQUAL(want_arrival[i], got[i].arrival);
}

TEST(SortedInsert, SignalSetAndObstacleBookStaySortedByIndex) {
    fleet::coverage::SignalSet signals;
    fleet::nodes::ObstacleBook book;
    const std::uint8_t order[] = {9, 2, 14, 0, 5, 11};
    for (std::uint8_t k : order) {
        fleet::coverage::Signal s;
        s.index = k;
        s.x_m = 10.0f;
        s.y_m = 10.0f;
        s.sigma_m = 5.0f;
        CHECK_TRUE(signals.add(s) == fleet::coverage::SignalAdd::Added);
        CHECK_TRUE(book.observe(k, 1.0f, 2.0f, 3.0f, 0u) == fleet::nodes::ObstacleBook::Update::Added);
    }
    UNSIGNED_LONGS_EQUAL(6, signals.count());
    for (std::uint8_t i = 1; i < signals.count(); ++i) CHECK_TRUE(signals[static_cast<std::uint8_t>(i - 1)].index < signals[i].index);
    UNSIGNED_LONGS_EQUAL(6, book.count());
    for (std::uint8_t i = 1; i < book.count(); ++i) CHECK_TRUE(book[static_cast<std::uint8_t>(i - 1)].index < book[i].index);
}
