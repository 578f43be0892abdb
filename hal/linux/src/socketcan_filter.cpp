#include "hal/linux/socketcan_filter.hpp"

namespace hal::lnx {

can_filter to_kernel_filter(const hal::CanFilter& filter) {
    can_filter k{};
    if (filter.mask == 0) return k;  // accept all
    const bool extended = filter.extended;
    const canid_t id_mask = extended ? kCanExtIdMask : kCanStdIdMask;
    k.can_id = (filter.id & id_mask) | (extended ? CAN_EFF_FLAG : 0u);
    k.can_mask = (filter.mask & id_mask) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    return k;
}

}  // namespace hal::lnx
