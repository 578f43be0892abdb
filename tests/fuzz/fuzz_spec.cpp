// Spec loader and engine. Input: spec text, then optionally a NUL and the bytes that drive
// the samples: [mask] [steps] [encoding] then location fields. The population is fixed
// (3 uav, 2 ugv, 2 signal, 2 obstacle, 1 target); mask bit k empties type k.
// Properties: no robustness, bound or member value the engine reports is NaN; bounds are
// ordered; every accepted sample steps; the sizing query's cell count suffices.
#include <cmath>
#include <cstring>
#include <optional>

#include "fuzz_common.hpp"
#include "monitor/engine.hpp"
#include "monitor/spec_parser.hpp"

namespace {

using namespace fleet::monitor;

constexpr float kPeriodS = 0.1f;
constexpr std::uint32_t kCellCount = 16384;
constexpr AgentIndex kCounts[kTypeCount] = {3, 2, 2, 2, 1};

Cell g_cells[kCellCount];
CompiledSpec g_spec;
std::optional<Engine> g_engine;
Snapshot g_snap;
Interval g_members[kMaxSlots];

// One coordinate: small integers (collisions, ties), fine fixed point, or any float bits
// (the snapshot drops non-finite ones).
float coordinate(fuzz::Bytes& in, std::uint8_t encoding) {
    switch (encoding & 3u) {
        case 0: return static_cast<float>(static_cast<std::int8_t>(in.u8()));
        case 1: return static_cast<float>(static_cast<std::int16_t>(in.u16())) / 64.0f;
        case 2: return in.f32_bits();
        default: {
            static constexpr float kPick[] = {0.0f, -0.0f, 1.0f, -1.0f, 0.15f, 50.0f, 1e-38f, 1e-45f,
                                              3.0e38f, -3.0e38f, 1e19f, -1e19f, 100.0f, 115.5f, -15.5f, 0.5f};
            return kPick[in.u8() & 15u];
        }
    }
}

void not_nan(float v, const char* what, int f) { FUZZ_CHECK(!std::isnan(v), "%s of formula %d is NaN", what, f); }

void sink(void*, std::uint8_t formula, std::uint32_t, float rho) { not_nan(rho, "sink robustness", formula); }

void check_reports(const Engine& e) {
    FUZZ_CHECK(e.window_overflows() == 0, "window overflow (%u)", e.window_overflows());
    for (std::uint8_t f = 0; f < e.formula_count(); ++f) {
        const FormulaReport& r = e.report(f);
        if (r.final_count > 0) not_nan(r.last_final, "last_final", f);
        if (r.rho0_final) not_nan(r.rho0, "rho0", f);
        if (r.pending) {
            not_nan(r.bounds.lo, "lower bound", f);
            not_nan(r.bounds.hi, "upper bound", f);
            FUZZ_CHECK(r.bounds.lo <= r.bounds.hi, "formula %d: bounds [%g, %g] inverted", f, double(r.bounds.lo),
                       double(r.bounds.hi));
        }
        const MemberReport m = e.members(f, g_members, static_cast<SlotIndex>(kMaxSlots));
        FUZZ_CHECK(!m.available || m.count <= kMaxSlots, "formula %d: %u members", f, unsigned(m.count));
        for (SlotIndex s = 0; m.available && s < m.count; ++s) {
            not_nan(g_members[s].lo, "member lower value", f);
            not_nan(g_members[s].hi, "member upper value", f);
        }
    }
}

void run(EvalMode mode, const std::uint8_t* data, std::size_t size) {
    fuzz::Bytes in(data, size);
    const std::uint8_t mask = in.u8();
    const int steps = 1 + in.u8() % 12;
    const std::uint8_t encoding = in.u8();
    Population pop;
    for (std::uint8_t k = 0; k < kTypeCount; ++k) pop.count[k] = ((mask >> k) & 1u) ? 0 : kCounts[k];

    Engine& e = g_engine.emplace();
    // The sizing query's answer is enough cells.
    const EngineStatus sizing = e.begin(g_spec, pop, nullptr, 0, mode);
    const std::uint32_t need = e.cells_required();
    const EngineStatus st = e.begin(g_spec, pop, g_cells, kCellCount, mode);
    if (sizing == EngineStatus::CellsTooFew && need <= kCellCount) {
        FUZZ_CHECK(st == EngineStatus::Ok, "sizing said %u cells, begin in %u: status %d", need, kCellCount,
                   static_cast<int>(st));
    }
    if (st != EngineStatus::Ok) return;
    FUZZ_CHECK(e.cells_required() <= kCellCount, "began in %u cells but needs %u", kCellCount, e.cells_required());
    e.set_sink(&sink, nullptr);
    for (int j = 0; j < steps; ++j) {
        g_snap.reset(pop);
        for (std::uint8_t k = 0; k < kTypeCount; ++k) {
            for (AgentIndex i = 0; i < pop.count[k]; ++i) {
                Location l;
                l.x_m = coordinate(in, encoding);
                l.y_m = coordinate(in, encoding);
                l.a0 = coordinate(in, encoding);
                l.a1 = coordinate(in, encoding);
                g_snap.set(LocRef{static_cast<LocType>(k), i}, l);
            }
        }
        const EngineStatus stepped = e.step(g_snap);
        FUZZ_CHECK(stepped == EngineStatus::Ok, "step %d: status %d", j, static_cast<int>(stepped));
        check_reports(e);
    }
    FUZZ_CHECK(e.finish() == EngineStatus::Ok, "finish failed");
    check_reports(e);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const void* nul = std::memchr(data, 0, size);
    const std::size_t text_len = nul ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(nul) - data) : size;
    LoadError err;
    if (load_spec(reinterpret_cast<const char*>(data), text_len, kPeriodS, g_spec, err) != LoadStatus::Ok) {
        FUZZ_CHECK(err.status != LoadStatus::Ok, "load failed without a status");
        char msg[192];
        err.format("fuzz", msg, sizeof msg);
        return 0;
    }
    const std::uint8_t* rest = nul ? data + text_len + 1 : data + size;
    const std::size_t rest_len = static_cast<std::size_t>(data + size - rest);
    run(EvalMode::Anchored, rest, rest_len);
    run(EvalMode::Stream, rest, rest_len);
    return 0;
}
