// hal::CanFilter -> kernel CAN_RAW_FILTER: standard and extended IDs must not
// alias, remote frames are excluded, mask 0 accepts everything.
#include <linux/can.h>

#include "hal/linux/socketcan_filter.hpp"

#include "CppUTest/TestHarness.h"

using hal::CanFilter;
using hal::lnx::to_kernel_filter;

namespace {
// The kernel's CAN_RAW match rule (net/can/af_can.c).
bool kernel_passes(const can_filter& f, canid_t frame_id) {
    return (frame_id & f.can_mask) == (f.can_id & f.can_mask);
}
}  // namespace

TEST_GROUP(SocketCanFilter){};

TEST(SocketCanFilter, StandardFilterMatchesOnlyStandardDataFrames) {
    const can_filter k = to_kernel_filter(CanFilter{0x123, 0x7FF});
    CHECK_EQUAL(0x123u, k.can_id);
    CHECK_EQUAL(0x7FFu | CAN_EFF_FLAG | CAN_RTR_FLAG, k.can_mask);
    CHECK(kernel_passes(k, 0x123));
    CHECK_FALSE(kernel_passes(k, 0x124));
    CHECK_FALSE(kernel_passes(k, 0x123 | CAN_EFF_FLAG));
    CHECK_FALSE(kernel_passes(k, 0x123 | CAN_RTR_FLAG));
}

TEST(SocketCanFilter, PartialStandardMaskSelectsARange) {
    const can_filter k = to_kernel_filter(CanFilter{0x120, 0x7F0});
    CHECK(kernel_passes(k, 0x120));
    CHECK(kernel_passes(k, 0x12F));
    CHECK_FALSE(kernel_passes(k, 0x130));
    CHECK_FALSE(kernel_passes(k, 0x125 | CAN_EFF_FLAG));
}

TEST(SocketCanFilter, ExtendedFilterMatchesOnlyExtendedFrames) {
    const can_filter k = to_kernel_filter(CanFilter{0x123, hal::kCanExtIdMask, true});
    CHECK_EQUAL(0x123u | CAN_EFF_FLAG, k.can_id);
    CHECK(kernel_passes(k, 0x123 | CAN_EFF_FLAG));
    CHECK_FALSE(kernel_passes(k, 0x123));
    CHECK_FALSE(kernel_passes(k, 0x123 | CAN_EFF_FLAG | CAN_RTR_FLAG));
}

TEST(SocketCanFilter, MaskZeroAcceptsEveryFrame) {
    const can_filter k = to_kernel_filter(CanFilter{0x555, 0});
    CHECK_EQUAL(0u, k.can_id);
    CHECK_EQUAL(0u, k.can_mask);
    CHECK(kernel_passes(k, 0x001));
    CHECK(kernel_passes(k, 0x1ABCDEF | CAN_EFF_FLAG));
}
