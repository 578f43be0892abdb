#pragma once
// Z_D(j, env) of README §1.4 as a slot mask of the binder's layout: static domains are all
// slots; a centre goes through the spatial index; `except` clears one slot.
#include "monitor/compiled_spec.hpp"
#include "monitor/location.hpp"
#include "monitor/snapshot.hpp"
#include "monitor/spatial_index.hpp"

namespace fleet::monitor {

/// The centre of a centred domain: its variable's location, or its fixed point.
inline void domain_centre(const Domain& d, const LocRef* env, const Snapshot& snap, float& cx, float& cy) {
    cx = d.px_m;
    cy = d.py_m;
    if (d.centre == CentreKind::Var) {
        const Location& c = snap.at(env[d.centre_var]);
        cx = c.x_m;
        cy = c.y_m;
    }
}

inline void domain_members(const Domain& d, const SlotLayout& layout, const LocRef* env, const Snapshot& snap,
                           const SpatialIndex& index, SlotMask& out) {
    out.reset(layout.size());
    if (d.centre == CentreKind::None) {
        out.fill(layout.size());
    } else {
        float cx, cy;
        domain_centre(d, env, snap, cx, cy);
        index.query(d.types, layout, cx, cy, d.d1_m, d.d2_m, out);
    }
    if (d.except_var != kNoVar) {
        const int s = layout.slot_of(env[d.except_var]);
        if (s >= 0) out.clear(static_cast<std::uint32_t>(s));
    }
}

/// Calls f(slot) for every set bit, in increasing slot order.
template <typename F>
void for_each_slot(const SlotMask& m, F&& f) {
    if constexpr (SlotMask::kListed > 0) {
        // Few members of a wide mask: sorting the list (insertion, ~hits^2 / 4 steps) beats
        // scanning the words while hits^2 <= 4 words.
        if (m.listed && static_cast<std::uint32_t>(m.hits) * m.hits <= 4u * m.words) {
            SlotIndex sorted[SlotMask::kListed];
            for (std::uint16_t i = 0; i < m.hits; ++i) {
                const SlotIndex v = m.hit[i];
                std::uint16_t j = i;
                for (; j > 0 && sorted[j - 1] > v; --j) sorted[j] = sorted[j - 1];
                sorted[j] = v;
            }
            for (std::uint16_t i = 0; i < m.hits; ++i) f(sorted[i]);
            return;
        }
    }
    for (std::uint16_t w = 0; w < m.words; ++w) {
        std::uint32_t bits = m.word[w];
        while (bits != 0) {
            const std::uint32_t b = static_cast<std::uint32_t>(__builtin_ctz(bits));
            f(static_cast<SlotIndex>(w * 32u + b));
            bits &= bits - 1u;
        }
    }
}

}  // namespace fleet::monitor
