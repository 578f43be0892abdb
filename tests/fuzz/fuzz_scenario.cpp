// Scenario loader. Input: JSON text. Properties: parse_scenario returns (no exception, no
// abort); false comes with a message; an accepted scenario yields tick counts, node
// configurations and the mission spec (specs/phi.sastl with its constants) without UB.
#include <fstream>
#include <sstream>
#include <string>

#include "apps/node_params.hpp"
#include "fuzz_common.hpp"
#include "io/read_file.hpp"
#include "monitor/spec_parser.hpp"
#include "scenario/mission_spec.hpp"
#include "scenario/scenario.hpp"

namespace {

std::string g_spec_text;
fleet::monitor::CompiledSpec g_spec;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    fleet::sim::read_file(FUZZ_SPEC_PATH, g_spec_text);
    FUZZ_CHECK(!g_spec_text.empty(), "cannot read %s", FUZZ_SPEC_PATH);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    fleet::sim::Scenario s;
    std::string error;
    if (!fleet::sim::parse_scenario(text, "fuzz.json", s, error)) {
        FUZZ_CHECK(!error.empty(), "rejected without a message");
        return 0;
    }
    FUZZ_CHECK(error.empty(), "accepted with an error: %s", error.c_str());
    FUZZ_CHECK(s.ticks_to_tc() >= 0 && s.ticks_to_tf() >= s.ticks_to_tc(), "ticks %d %d", s.ticks_to_tc(),
               s.ticks_to_tf());
    for (int i = 0; i < s.uavs; ++i) (void)fleet::sim::uav_config(s, i);
    for (int i = 0; i < s.ugvs; ++i) (void)fleet::sim::ugv_config(s, i);
    (void)fleet::sim::monitor_config(s);
    const std::string spec = fleet::sim::with_scenario_constants(g_spec_text, s);
    fleet::monitor::LoadError err;
    (void)fleet::monitor::load_spec(spec.data(), spec.size(), static_cast<float>(s.tick_period_ms) / 1000.0f, g_spec,
                                    err);
    return 0;
}
