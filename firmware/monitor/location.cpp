#include "monitor/location.hpp"

namespace fleet::monitor {

const char* type_name(LocType t) {
    switch (t) {
        case LocType::Uav: return "uav";
        case LocType::Ugv: return "ugv";
        case LocType::Signal: return "signal";
        case LocType::Obstacle: return "obstacle";
        case LocType::Target: return "target";
    }
    return "?";
}

const char* attr_name(Attr a) {
    switch (a) {
        case Attr::X: return "x";
        case Attr::Y: return "y";
        case Attr::Cx: return "cx";
        case Attr::Cy: return "cy";
        case Attr::Tx: return "tx";
        case Attr::Ty: return "ty";
        case Attr::Sigma: return "sigma";
        case Attr::R: return "r";
    }
    return "?";
}

}  // namespace fleet::monitor
