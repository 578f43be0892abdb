#pragma once
// One UGV's target x* as the handoff and the monitor's corrections make it: the rule the UGV
// node, the monitor node and the simulator share (each keeps one per UGV it follows).
// At t_c UAV i hands its final position over as x* (UAV_Handoff) and repeats it once per
// second; the monitor may correct x* (MON_Target, phi3's predicate with clearance). A repeated
// handoff (the same x*) keeps a correction already adopted; a new x* replaces the target and
// drops the correction.

namespace fleet::nodes {

struct HandoffTarget {
    bool has = false;        ///< a handoff has named this UGV
    bool corrected = false;  ///< x_m, y_m is a correction, not the handoff's x*
    float handoff_x_m = 0.0f, handoff_y_m = 0.0f;  ///< the handoff's x*
    float x_m = 0.0f, y_m = 0.0f;                  ///< what the UGV drives to

    /// Takes a handoff's x*; false (nothing changes) when it repeats the one held.
    bool take_handoff(float x, float y) {
        if (has && x == handoff_x_m && y == handoff_y_m) return false;
        has = true;
        corrected = false;
        handoff_x_m = x_m = x;
        handoff_y_m = y_m = y;
        return true;
    }

    /// Adopts a correction of x*.
    void correct(float x, float y) {
        x_m = x;
        y_m = y;
        corrected = true;
    }
};

}  // namespace fleet::nodes
