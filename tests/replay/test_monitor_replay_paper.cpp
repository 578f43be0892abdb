// Done-when of offline monitoring: re-monitoring the recorded paper_default mission with the
// shipped spec reproduces the live run's report.csv and robustness.csv byte for byte.
#include "replay_helpers.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using namespace fleet::test;

TEST_GROUP(MonitorReplayPaper){};

TEST(MonitorReplayPaper, ShippedSpecReproducesTheLiveRun) {
    std::string error;
    const std::string live = record_mission("paper_default.json", "paper_live", error);
    CHECK_TEXT(!live.empty(), error.c_str());
    const std::string out = fresh_dir("paper_replay");
    LONGS_EQUAL(0, fleet_monitor({"--replay", live + "/bus.log", "--scenario", scenario_path("paper_default.json"),
                                  "--out", out}));
    const std::string report = slurp(live + "/report.csv");
    CHECK(report.find("phi3,") != std::string::npos);
    CHECK(report == slurp(out + "/report.csv"));
    CHECK(slurp(live + "/robustness.csv").size() > 100000);
    CHECK(slurp(live + "/robustness.csv") == slurp(out + "/robustness.csv"));
}
