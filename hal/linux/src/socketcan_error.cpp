#include "hal/linux/socketcan_error.hpp"


namespace hal::lnx {

namespace {

void enter(CanErrorStats& s, CanControllerState next) {
    if (next == s.state) return;
    if (s.state == CanControllerState::BusOff) ++s.bus_off_recoveries;
    switch (next) {
        case CanControllerState::BusOff: ++s.bus_off_events; break;
        case CanControllerState::ErrorPassive: ++s.error_passive_events; break;
        case CanControllerState::ErrorWarning: ++s.error_warning_events; break;
        case CanControllerState::ErrorActive: break;
    }
    s.state = next;
}

}  // namespace

void account_error_frame(const can_frame& frame, CanErrorStats& s) {
    const canid_t id = frame.can_id;
    if ((id & CAN_ERR_FLAG) == 0) return;
    ++s.error_frames;
    const std::uint8_t* d = frame.data;
    const bool data = frame.len == CAN_ERR_DLC;  // the class bits alone are valid with fewer bytes
    if ((id & CAN_ERR_TX_TIMEOUT) != 0) ++s.tx_timeouts;
    if ((id & CAN_ERR_LOSTARB) != 0) ++s.lost_arbitration;
    if ((id & CAN_ERR_PROT) != 0) ++s.protocol_errors;
    if ((id & CAN_ERR_TRX) != 0) ++s.transceiver_errors;
    if ((id & CAN_ERR_ACK) != 0) ++s.no_ack;
    if ((id & CAN_ERR_BUSERROR) != 0) ++s.bus_errors;
#ifdef CAN_ERR_CNT
    if ((id & CAN_ERR_CNT) != 0 && data) {
        s.tec = d[6];
        s.rec = d[7];
    }
#endif
    // Order matters when one frame says several things: a restart first, then the state.
    if ((id & CAN_ERR_RESTARTED) != 0) {
        ++s.restarts;
        enter(s, CanControllerState::ErrorActive);
    }
    if ((id & CAN_ERR_CRTL) != 0 && data) {
        const std::uint8_t c = d[1];
        if ((c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0) ++s.controller_overflows;
        if ((c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
            enter(s, CanControllerState::ErrorPassive);
        } else if ((c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) {
            enter(s, CanControllerState::ErrorWarning);
        } else if ((c & CAN_ERR_CRTL_ACTIVE) != 0) {
            enter(s, CanControllerState::ErrorActive);
        }
    }
    if ((id & CAN_ERR_BUSOFF) != 0) enter(s, CanControllerState::BusOff);
}

const char* controller_state_name(CanControllerState state) {
    switch (state) {
        case CanControllerState::ErrorActive: return "error-active";
        case CanControllerState::ErrorWarning: return "error-warning";
        case CanControllerState::ErrorPassive: return "error-passive";
        case CanControllerState::BusOff: return "bus-off";
    }
    return "?";
}

}  // namespace hal::lnx
