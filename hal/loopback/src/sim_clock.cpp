#include "hal/loopback/sim_clock.hpp"

namespace hal::loopback {

TimeNs SimClock::now_ns() const { return now_ns_; }

void SimClock::sleep_until_ns(TimeNs deadline_ns) {
    if (deadline_ns > now_ns_) now_ns_ = deadline_ns;
}

bool SimClock::advance_to(TimeNs t_ns) {
    if (t_ns < now_ns_) return false;
    now_ns_ = t_ns;
    return true;
}

bool SimClock::advance_by(TimeNs dt_ns) {
    const TimeNs next = now_ns_ + dt_ns;
    if (next < now_ns_) return false;  // wrapped
    now_ns_ = next;
    return true;
}

}  // namespace hal::loopback
