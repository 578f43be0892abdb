// SocketCanPort error paths. These hold on any Linux host, with or without CAN
// in the kernel: a missing or unusable interface fails open() with a reason,
// and the closed port answers IoError instead of crashing.
#include <cstring>

#include "alloc_counter.hpp"
#include "frame_helpers.hpp"
#include "hal/linux/posix_clock.hpp"
#include "hal/linux/socketcan_port.hpp"

#include "CppUTest/TestHarness.h"

using hal::CanFilter;
using hal::CanFrame;
using hal::CanStatus;
using hal::kNsPerMs;
using hal::lnx::PosixClock;
using hal::lnx::SocketCanPort;
using hal_test::make_frame;

namespace {
bool contains(const char* text, const char* part) { return std::strstr(text, part) != nullptr; }
}  // namespace

TEST_GROUP(SocketCanPort) {
    PosixClock clock;
    CanFrame rx;
};

TEST(SocketCanPort, NoDiagnosticBeforeAnyFailure) {
    SocketCanPort port("vcan0", clock);
    STRCMP_EQUAL("", port.last_error());
    CHECK_FALSE(port.is_open());
    STRCMP_EQUAL("vcan0", port.interface_name());
}

TEST(SocketCanPort, MissingInterfaceFailsWithADiagnosticNamingIt) {
    SocketCanPort port("nosuchcan9", clock);
    CHECK_FALSE(port.open());
    CHECK_FALSE(port.is_open());
    CHECK(std::strlen(port.last_error()) > 0);
    CHECK(contains(port.last_error(), "nosuchcan9"));
}

TEST(SocketCanPort, ClosedPortAnswersIoErrorAndCountsIt) {
    SocketCanPort port("nosuchcan9", clock);
    CHECK_FALSE(port.open());
    CHECK(CanStatus::IoError == port.send(make_frame(0x100)));
    CHECK(CanStatus::IoError == port.receive(rx));
    CHECK(CanStatus::IoError == port.receive_until(rx, clock.now_ns() + 10 * kNsPerMs));
    CHECK_EQUAL(3u, port.counters().io_errors);
    CHECK_EQUAL(0u, port.counters().tx_frames);
    CHECK(contains(port.last_error(), "not open"));
}

TEST(SocketCanPort, MalformedFrameIsInvalidEvenOnAClosedPort) {
    SocketCanPort port("nosuchcan9", clock);
    CHECK(CanStatus::Invalid == port.send(make_frame(0x100, 9)));
    CHECK(CanStatus::Invalid == port.send(make_frame(0x800, 8)));
    CHECK_EQUAL(2u, port.counters().tx_invalid);
    CHECK_EQUAL(0u, port.counters().io_errors);
}

TEST(SocketCanPort, NameLongerThanIfnamsizIsRejectedBeforeTouchingTheOs) {
    SocketCanPort sixteen("abcdefghijklmnop", clock);  // 16 chars + NUL > IFNAMSIZ
    CHECK_FALSE(sixteen.open());
    CHECK(contains(sixteen.last_error(), "IFNAMSIZ"));

    SocketCanPort very_long("a_really_long_interface_name_that_no_kernel_accepts", clock);
    CHECK_FALSE(very_long.open());
    CHECK(contains(very_long.last_error(), "IFNAMSIZ"));
    CHECK(CanStatus::IoError == very_long.send(make_frame(0x100)));

    SocketCanPort fifteen("abcdefghijklmno", clock);  // longest legal name: fails only as missing
    CHECK_FALSE(fifteen.open());
    CHECK_FALSE(contains(fifteen.last_error(), "IFNAMSIZ"));
    CHECK(contains(fifteen.last_error(), "abcdefghijklmno"));
}

TEST(SocketCanPort, EmptyOrNullNameIsRejected) {
    SocketCanPort empty("", clock);
    CHECK_FALSE(empty.open());
    CHECK(std::strlen(empty.last_error()) > 0);
    SocketCanPort null_name(nullptr, clock);
    CHECK_FALSE(null_name.open());
    CHECK(std::strlen(null_name.last_error()) > 0);
}

TEST(SocketCanPort, NonCanInterfaceFailsCleanly) {
    // "lo" exists everywhere: refused by socket(PF_CAN) without CAN support,
    // by bind() (not a CAN device) with it. Either way: false plus a reason.
    SocketCanPort port("lo", clock);
    CHECK_FALSE(port.open());
    CHECK(std::strlen(port.last_error()) > 0);
    CHECK(CanStatus::IoError == port.receive(rx));
}

TEST(SocketCanPort, FiltersAreCheckedAndStoredWhileClosed) {
    SocketCanPort port("nosuchcan9", clock);
    CanFilter filters[SocketCanPort::kMaxFilters + 1] = {};
    CHECK(CanStatus::Ok == port.set_filters(filters, SocketCanPort::kMaxFilters));
    CHECK(CanStatus::TooMany == port.set_filters(filters, SocketCanPort::kMaxFilters + 1));
    CHECK(CanStatus::Invalid == port.set_filters(nullptr, 2));
    const CanFilter too_wide[] = {{0x40000000u, 0xFFFFFFFFu}};
    CHECK(CanStatus::Invalid == port.set_filters(too_wide, 1));
    CHECK(CanStatus::Ok == port.set_filters(nullptr, 0));
}

TEST(SocketCanPort, RetryingAFailedOpenIsHarmless) {
    SocketCanPort port("nosuchcan9", clock);
    for (int i = 0; i < 3; ++i) CHECK_FALSE(port.open());
    port.close();
    port.close();
    CHECK_FALSE(port.is_open());
}

TEST(SocketCanPort, ErrorPathsDoNotAllocate) {
    // A node whose bus is gone keeps stepping: the failing calls must stay as
    // cheap and heap-free as the normal ones.
    SocketCanPort port("nosuchcan9", clock);
    CHECK_FALSE(port.open());
    fleet::test::AllocationWindow window;
    for (int i = 0; i < 100; ++i) {
        port.send(make_frame(0x100));
        port.receive(rx);
        port.receive_until(rx, clock.now_ns());
    }
    LONGS_EQUAL(0, static_cast<long>(window.allocations()));
    CHECK_EQUAL(300u, port.counters().io_errors);
}

TEST(SocketCanPort, WakeFiltersAreCheckedAndStoredWhileClosed) {
    SocketCanPort port("nosuchcan9", clock);
    const CanFilter sync[] = {{0x010u, 0x7FFu}};
    CHECK(CanStatus::Ok == port.set_wake_filters(sync, 1));
    CanFilter many[SocketCanPort::kMaxWakeFilters + 1] = {};
    for (CanFilter& f : many) f = sync[0];
    CHECK(CanStatus::TooMany == port.set_wake_filters(many, SocketCanPort::kMaxWakeFilters + 1));
    CHECK(CanStatus::Invalid == port.set_wake_filters(nullptr, 1));
    // Accept-all would wake on every frame: what the wake socket is there to avoid.
    const CanFilter all[] = {{0, 0}};
    CHECK(CanStatus::Invalid == port.set_wake_filters(all, 1));
    const CanFilter too_wide[] = {{0x800u, 0xFFFu}};
    CHECK(CanStatus::Invalid == port.set_wake_filters(too_wide, 1));
    CHECK(CanStatus::Ok == port.set_wake_filters(nullptr, 0));
    CHECK_FALSE(port.open());  // a missing interface fails as before, wake socket or not
    CHECK(contains(port.last_error(), "nosuchcan9"));
}

TEST(SocketCanPort, BatchedSendOnAClosedPortIsRefusedNotQueued) {
    SocketCanPort port("nosuchcan9", clock);
    port.set_tx_batching(true);
    CHECK(CanStatus::IoError == port.send(make_frame(0x100)));
    CHECK_EQUAL(0u, port.tx_queued());
    CHECK(CanStatus::Invalid == port.send(make_frame(0x100, 9)));
    CHECK(CanStatus::Ok == port.flush());  // nothing queued: nothing to fail
    CHECK_EQUAL(1u, port.counters().io_errors);
    CHECK_EQUAL(1u, port.counters().tx_invalid);
}
