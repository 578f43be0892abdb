#pragma once
// SocketCAN error frames (linux/can/error.h) read as controller state and events: what a
// node needs to know about the bus it sends on. Pure functions, no socket: host-testable.
#include <linux/can.h>
#include <linux/can/error.h>

#include <cstdint>

namespace hal::lnx {

/// ISO 11898-1 fault confinement, as the driver reports it in error frames.
enum class CanControllerState : std::uint8_t { ErrorActive = 0, ErrorWarning, ErrorPassive, BusOff };

/// Error classes the port listens to (CAN_RAW_ERR_FILTER): all of them.
constexpr can_err_mask_t kErrorFrameMask = CAN_ERR_MASK;
/// Error frames that change what a node may do (bus-off, restart, controller state):
/// they wake a waiting port like the frame that ends a phase.
constexpr can_err_mask_t kStateErrorMask = CAN_ERR_BUSOFF | CAN_ERR_RESTARTED | CAN_ERR_CRTL;

/// Monotonic except the snapshots (state, tec, rec).
struct CanErrorStats {
    std::uint32_t error_frames = 0;          ///< every error frame read
    std::uint32_t bus_off_events = 0;        ///< entries into bus-off
    std::uint32_t bus_off_recoveries = 0;    ///< bus-off left (restart or error-active report)
    std::uint32_t restarts = 0;              ///< CAN_ERR_RESTARTED: the driver restarted the controller
    std::uint32_t error_passive_events = 0;  ///< entries into error-passive
    std::uint32_t error_warning_events = 0;  ///< entries into error-warning
    std::uint32_t controller_overflows = 0;  ///< controller RX/TX buffer overflow reported
    std::uint32_t tx_timeouts = 0;           ///< CAN_ERR_TX_TIMEOUT
    std::uint32_t lost_arbitration = 0;      ///< CAN_ERR_LOSTARB
    std::uint32_t protocol_errors = 0;       ///< CAN_ERR_PROT (form, stuff, bit, CRC ...)
    std::uint32_t no_ack = 0;                ///< CAN_ERR_ACK: nobody acknowledged a frame
    std::uint32_t transceiver_errors = 0;    ///< CAN_ERR_TRX
    std::uint32_t bus_errors = 0;            ///< CAN_ERR_BUSERROR
    std::uint32_t tx_dropped_bus_off = 0;    ///< send() refused while bus-off (also tx_dropped_full)
    CanControllerState state = CanControllerState::ErrorActive;  ///< snapshot
    std::uint8_t tec = 0;                    ///< snapshot: transmit error counter (CAN_ERR_CNT)
    std::uint8_t rec = 0;                    ///< snapshot: receive error counter (CAN_ERR_CNT)
};

/// Accounts one error frame (can_id has CAN_ERR_FLAG; anything else is ignored) into s.
/// A frame that reports several classes counts each. Bus-off is left by a restart or an
/// error-active report; a state report while bus-off is the controller running again.
void account_error_frame(const can_frame& frame, CanErrorStats& s);

/// "error-active", "error-warning", "error-passive", "bus-off".
const char* controller_state_name(CanControllerState state);

}  // namespace hal::lnx
