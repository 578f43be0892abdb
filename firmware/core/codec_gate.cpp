// Instantiates every generated codec and its Inbox, so every build of the firmware
// library (including the Cortex-M4F gate) compiles all of them under firmware rules.
#include "core/inbox.hpp"
#include "fleet_can/codecs.hpp"

#define FLEET_INSTANTIATE_INBOX(T) template class fleet::core::Inbox<fleet::can::T>;
FLEET_CAN_FAMILIES(FLEET_INSTANTIATE_INBOX)
#undef FLEET_INSTANTIATE_INBOX
