#pragma once
// The SYNC-silence watchdog of a node image (targets/stm32f446/images/image_loop.hpp): the
// housekeeping tick calls on_period() once per node period, a received SIM_Sync calls
// on_sync(). A silence of kPeriods periods in a row - the time master or the bus is gone - is
// counted once, however long it lasts; the next SYNC re-arms it. Pure logic, so it is tested on
// the host (tests/reliability/test_sync_silence.cpp).
#include <cstdint>

namespace fleet::core {

class SyncSilenceWatchdog {
public:
    explicit constexpr SyncSilenceWatchdog(std::uint32_t periods) : periods_(periods == 0 ? 1 : periods) {}

    void on_sync() { silent_periods_ = 0; }
    /// True in the period that completes a silence (then it is counted).
    bool on_period() {
        if (silent_periods_ < periods_) ++silent_periods_;
        else return false;  // still silent: already counted
        if (silent_periods_ < periods_) return false;
        ++silences_;
        return true;
    }
    std::uint32_t silences() const { return silences_; }
    bool silent() const { return silent_periods_ >= periods_; }

private:
    std::uint32_t periods_;
    std::uint32_t silent_periods_ = 0;
    std::uint32_t silences_ = 0;
};

}  // namespace fleet::core
