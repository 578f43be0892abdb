// SocketCAN error frames as the driver writes them (linux/can/error.h) read into controller
// state and events: bus-off is entered once and left by a restart, passive and warning
// entries are counted once each, classes that come together are all counted.
#include <linux/can/error.h>

#include "hal/linux/socketcan_error.hpp"

#include "CppUTest/TestHarness.h"

using hal::lnx::account_error_frame;
using hal::lnx::CanControllerState;
using hal::lnx::CanErrorStats;

namespace {
can_frame error_frame(canid_t classes, std::uint8_t ctrl = 0) {
    can_frame k{};
    k.can_id = CAN_ERR_FLAG | classes;
    k.len = CAN_ERR_DLC;
    k.data[1] = ctrl;
    return k;
}
}  // namespace

TEST_GROUP(SocketCanError) {
    CanErrorStats s;
};

TEST(SocketCanError, BusOffIsEnteredOnceAndLeftByARestart) {
    account_error_frame(error_frame(CAN_ERR_BUSOFF), s);
    account_error_frame(error_frame(CAN_ERR_BUSOFF), s);  // the driver may repeat it
    CHECK(CanControllerState::BusOff == s.state);
    CHECK_EQUAL(1u, s.bus_off_events);
    CHECK_EQUAL(0u, s.bus_off_recoveries);
    account_error_frame(error_frame(CAN_ERR_RESTARTED), s);
    CHECK(CanControllerState::ErrorActive == s.state);
    CHECK_EQUAL(1u, s.restarts);
    CHECK_EQUAL(1u, s.bus_off_recoveries);
    CHECK_EQUAL(3u, s.error_frames);
}

TEST(SocketCanError, PassiveAndWarningEntriesAreCountedOnceEach) {
    account_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING), s);
    CHECK(CanControllerState::ErrorWarning == s.state);
    account_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING | CAN_ERR_CRTL_RX_WARNING), s);
    account_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE), s);
    CHECK(CanControllerState::ErrorPassive == s.state);
    account_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE), s);
    CHECK(CanControllerState::ErrorActive == s.state);
    CHECK_EQUAL(1u, s.error_warning_events);
    CHECK_EQUAL(1u, s.error_passive_events);
    CHECK_EQUAL(0u, s.bus_off_events);
}

TEST(SocketCanError, ErrorActiveReportLeavesBusOff) {
    account_error_frame(error_frame(CAN_ERR_BUSOFF), s);
    account_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE), s);
    CHECK(CanControllerState::ErrorActive == s.state);
    CHECK_EQUAL(1u, s.bus_off_recoveries);
}

TEST(SocketCanError, ClassesReportedTogetherAreAllCounted) {
    account_error_frame(error_frame(CAN_ERR_PROT | CAN_ERR_ACK | CAN_ERR_BUSERROR | CAN_ERR_LOSTARB |
                                    CAN_ERR_TX_TIMEOUT | CAN_ERR_TRX), s);
    CHECK_EQUAL(1u, s.protocol_errors);
    CHECK_EQUAL(1u, s.no_ack);
    CHECK_EQUAL(1u, s.bus_errors);
    CHECK_EQUAL(1u, s.lost_arbitration);
    CHECK_EQUAL(1u, s.tx_timeouts);
    CHECK_EQUAL(1u, s.transceiver_errors);
    CHECK(CanControllerState::ErrorActive == s.state);
}

TEST(SocketCanError, ControllerOverflowIsCountedWithoutAStateChange) {
    account_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW), s);
    CHECK_EQUAL(1u, s.controller_overflows);
    CHECK(CanControllerState::ErrorActive == s.state);
}

TEST(SocketCanError, ErrorCountersAreTakenFromTheFrame) {
    can_frame k = error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_TX_PASSIVE);
    k.data[6] = 130;
    k.data[7] = 7;
    account_error_frame(k, s);
    CHECK_EQUAL(130, s.tec);
    CHECK_EQUAL(7, s.rec);
    CHECK(CanControllerState::ErrorPassive == s.state);
}

TEST(SocketCanError, ShortErrorFrameCountsItsClassesButNotItsData) {
    can_frame k = error_frame(CAN_ERR_CRTL | CAN_ERR_BUSOFF, CAN_ERR_CRTL_RX_PASSIVE);
    k.len = 2;  // truncated payload: the class bits are still the driver's word
    account_error_frame(k, s);
    CHECK(CanControllerState::BusOff == s.state);
    CHECK_EQUAL(0u, s.error_passive_events);
}

TEST(SocketCanError, DataFrameIsIgnored) {
    can_frame k{};
    k.can_id = CAN_ERR_BUSOFF;  // the same bits without CAN_ERR_FLAG are an identifier
    account_error_frame(k, s);
    CHECK_EQUAL(0u, s.error_frames);
    CHECK(CanControllerState::ErrorActive == s.state);
}
