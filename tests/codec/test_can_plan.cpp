// The CAN plan's meanings as generated, against the DBC's own text (read here with a small
// parser of its own, not through canmatrix or the generator): every VAL_ entry is a generated
// enum code or constant with that value and name, and nothing else was generated; the
// FleetSaturate attribute is what the encoders do; every message's transmitter and receivers
// are what the per-role sender lists and acceptance filters (fleet_can/routes.hpp) say.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "CppUTest/TestHarness.h"
#include "fleet_can/catalogue.hpp"
#include "fleet_can/routes.hpp"
#include "nodes/route_filters.hpp"

using fleet::can::CodecStatus;
using fleet::can::FamilyInfo;

namespace {

struct DbcSignal {
    double factor = 1.0, offset = 0.0;
};

struct DbcMessage {
    std::string sender;
    std::set<std::string> receivers;
    std::map<std::string, DbcSignal> signals;
};

struct Dbc {
    std::map<std::uint32_t, DbcMessage> messages;
    // (id, signal) -> raw -> name
    std::map<std::pair<std::uint32_t, std::string>, std::map<long long, std::string>> values;
    std::set<std::pair<std::uint32_t, std::string>> enumerations, saturating;
};

Dbc read_dbc() {
    Dbc dbc;
    std::ifstream in(FLEET_DBC_PATH);
    CHECK_TEXT(in.good(), "can_dbc/fleet.dbc not readable");
    std::string line;
    std::uint32_t current = 0;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string kw;
        ls >> kw;
        if (kw == "BO_") {
            std::string name, dlc;
            ls >> current >> name >> dlc;
            ls >> dbc.messages[current].sender;
        } else if (kw == "SG_") {
            std::string name, colon, layout, scale;
            ls >> name >> colon >> layout >> scale;
            DbcSignal s;
            std::sscanf(scale.c_str(), "(%lf,%lf)", &s.factor, &s.offset);
            dbc.messages[current].signals[name] = s;
            const std::string rx = line.substr(line.rfind(' ') + 1);
            std::stringstream rs(rx);
            std::string r;
            while (std::getline(rs, r, ',')) {
                if (r != "Vector__XXX") dbc.messages[current].receivers.insert(r);
            }
        } else if (kw == "VAL_") {
            std::uint32_t id = 0;
            std::string sig;
            if (!(ls >> id >> sig)) continue;  // the NS_ section's keyword list
            auto& table = dbc.values[{id, sig}];
            long long raw = 0;
            while (ls >> raw) {
                std::string quoted;
                ls >> std::ws;
                std::getline(ls, quoted, '"');
                std::getline(ls, quoted, '"');
                table[raw] = quoted;
            }
        } else if (kw == "BA_") {
            std::string attr, obj, sig;
            std::uint32_t id = 0;
            ls >> attr >> obj;
            if (obj != "SG_") continue;
            ls >> id >> sig;
            if (attr == "\"FleetValueTable\"") dbc.enumerations.insert({id, sig});
            if (attr == "\"FleetSaturate\"") {
                int v = 0;
                ls >> v;
                if (v == 1) dbc.saturating.insert({id, sig});
            }
        }
    }
    return dbc;
}


const fleet::can::SignalInfo* signal_of(const FamilyInfo& f, const std::string& name) {
    for (std::size_t k = 0; k < f.signal_count; ++k) {
        if (name == f.signals[k].name) return &f.signals[k];
    }
    return nullptr;
}

}  // namespace

// Read per test: a cached copy would count as a leak to CppUTest's leak detector.
TEST_GROUP(CanPlan) {
    Dbc parsed;
    void setup() override { parsed = read_dbc(); }
    void teardown() override { parsed = Dbc{}; }
    const Dbc& dbc() const { return parsed; }
};

TEST(CanPlan, EveryValueTableEntryOfTheDbcIsAGeneratedConstantWithItsValueAndName) {
    std::set<std::tuple<std::string, std::string, long long>> seen;
    for (const auto& [key, table] : dbc().values) {
        const FamilyInfo* f = fleet::can::find_family(key.first);
        CHECK_TEXT(f != nullptr, ("VAL_ on an ID without a codec: " + std::to_string(key.first)).c_str());
        const DbcSignal& sig = dbc().messages.at(key.first).signals.at(key.second);
        const bool enumeration = dbc().enumerations.count(key) != 0;
        for (const auto& [raw, name] : table) {
            seen.insert({f->name, key.second, raw});
            const fleet::can::ValueInfo* found = nullptr;
            for (const fleet::can::ValueInfo& v : fleet::can::kValues) {
                if (f->name == std::string(v.family) && key.second == v.signal && v.raw == raw) found = &v;
            }
            const std::string where = std::string(f->name) + "." + key.second + " " + std::to_string(raw);
            CHECK_TEXT(found != nullptr, ("not generated: " + where).c_str());
            STRCMP_EQUAL_TEXT(name.c_str(), found->name, where.c_str());
            CHECK_EQUAL_TEXT(enumeration, found->enumeration, where.c_str());
            // An enum's code is the raw value; a constant is the physical value of the raw one.
            const double want = enumeration ? static_cast<double>(raw)
                                            : static_cast<double>(static_cast<float>(raw * sig.factor + sig.offset));
            DOUBLES_EQUAL_TEXT(want, found->constant, std::fabs(want) * 1e-7, where.c_str());
        }
    }
    // Nothing generated that the DBC does not declare.
    LONGS_EQUAL(seen.size(), sizeof(fleet::can::kValues) / sizeof(fleet::can::kValues[0]));
}

TEST(CanPlan, TheMeaningsTheNodesUseAreTheDbcs) {
    using namespace fleet::can;
    CHECK_EQUAL(3, code(Verdict::Unknown));
    STRCMP_EQUAL("violated", value_name(Verdict::Violated));
    CHECK_EQUAL(63, MonVerdict::kAgentAggregate);
    CHECK_EQUAL(3, code(QpStatus::NotRun));
    STRCMP_EQUAL("moving_track", value_name(TargetReason::MovingTrack));
    DOUBLES_EQUAL(4.095, UgvStatus::kSlackSaturated, 1e-6);
    DOUBLES_EQUAL(-500.0, MonRobustness::kRobLowerUnboundedBelow, 0.0);
    DOUBLES_EQUAL(500.0, MonRobustness::kRobUpperUnboundedAbove, 0.0);
    CHECK_EQUAL(2, code(Phase::Ended));
}

TEST(CanPlan, SaturatingFieldsAreTheDbcsAndSendTheirEnds) {
    std::size_t saturating = 0;
    for (const FamilyInfo& f : fleet::can::kFamilies) {
        for (std::size_t k = 0; k < f.signal_count; ++k) {
            const fleet::can::SignalInfo& s = f.signals[k];
            const bool want = dbc().saturating.count({f.base_id, s.name}) != 0;
            CHECK_EQUAL_TEXT(want, s.saturates, (std::string(f.name) + "." + s.name).c_str());
            if (!s.saturates) continue;
            ++saturating;
            double v[fleet::can::kMaxSignalsPerFamily] = {};
            for (std::size_t j = 0; j < f.signal_count; ++j) v[j] = f.signals[j].minimum;
            const double beyond[] = {s.maximum + 10.0, INFINITY, s.minimum - 10.0, -INFINITY};
            const double ends[] = {s.maximum, s.maximum, s.minimum, s.minimum};
            for (int b = 0; b < 4; ++b) {
                v[k] = beyond[b];
                hal::CanFrame frame;
                LONGS_EQUAL(static_cast<long>(CodecStatus::Ok), static_cast<long>(f.encode_values(v, 0, 0, frame)));
                double out[fleet::can::kMaxSignalsPerFamily];
                std::uint8_t alive = 0, inst = 0;
                LONGS_EQUAL(static_cast<long>(CodecStatus::Ok), static_cast<long>(f.decode_values(frame, out, alive, inst)));
                DOUBLES_EQUAL(ends[b], out[k], s.factor * 0.01 + std::fabs(ends[b]) * 1e-6);
            }
            v[k] = NAN;
            hal::CanFrame frame;
            LONGS_EQUAL(static_cast<long>(CodecStatus::NotFinite), static_cast<long>(f.encode_values(v, 0, 0, frame)));
        }
    }
    LONGS_EQUAL(dbc().saturating.size() > 0 ? 1 : 0, saturating > 0 ? 1 : 0);
}

namespace {

struct RoleTables {
    const char* prefix;  // DBC node name, or vehicle name stem ("UAV_")
    const fleet::can::Route* sends;
    std::uint8_t send_count;
    const fleet::can::Route* receives;
    std::uint8_t receive_count;
    std::uint8_t vehicles;  // 0: SIM or MONITOR
};

const RoleTables kRoles[] = {
    {"SIM", fleet::can::kSimSends, fleet::can::kSimSendsCount, fleet::can::kSimReceives, fleet::can::kSimReceivesCount, 0},
    {"MONITOR", fleet::can::kMonitorSends, fleet::can::kMonitorSendsCount, fleet::can::kMonitorReceives,
     fleet::can::kMonitorReceivesCount, 0},
    {"UAV_", fleet::can::kUavSends, fleet::can::kUavSendsCount, fleet::can::kUavReceives, fleet::can::kUavReceivesCount,
     fleet::can::UavState::kInstances},
    {"UGV_", fleet::can::kUgvSends, fleet::can::kUgvSendsCount, fleet::can::kUgvReceives, fleet::can::kUgvReceivesCount,
     fleet::can::UgvState::kInstances},
};

std::string node_name(const RoleTables& r, int k) {
    if (r.vehicles == 0) return r.prefix;
    char buf[16];
    std::snprintf(buf, sizeof buf, "%s%02d", r.prefix, k);
    return buf;
}

/// The IDs node k of role r sends, as its route table says.
bool route_covers(const fleet::can::Route* routes, std::uint8_t count, std::uint32_t id, int k) {
    for (std::uint8_t j = 0; j < count; ++j) {
        const fleet::can::Route& x = routes[j];
        if (x.own_instance ? id == x.base_id + static_cast<std::uint32_t>(k)
                           : id >= x.base_id && id < x.base_id + x.instances) {
            return true;
        }
    }
    return false;
}

}  // namespace

TEST(CanPlan, SenderListsAreTheDbcsTransmitters) {
    for (const auto& [id, msg] : dbc().messages) {
        if (fleet::can::find_family(id) == nullptr) continue;  // SecOC authenticators: no codec, no route
        for (const RoleTables& r : kRoles) {
            for (int k = 0; k < (r.vehicles == 0 ? 1 : r.vehicles); ++k) {
                const bool sends = msg.sender == node_name(r, k);
                CHECK_EQUAL_TEXT(sends, route_covers(r.sends, r.send_count, id, k),
                                 (node_name(r, k) + " and ID " + std::to_string(id)).c_str());
            }
        }
    }
}

TEST(CanPlan, ReceiverListsAndVehicleFiltersAreTheDbcsReceivers) {
    for (const RoleTables& r : kRoles) {
        for (int k = 0; k < (r.vehicles == 0 ? 1 : r.vehicles); ++k) {
            hal::CanFilter filters[16];
            CHECK(r.receive_count <= 16);
            fleet::nodes::route_filters(r.receives, r.receive_count, static_cast<std::uint8_t>(k), filters);
            for (const auto& [id, msg] : dbc().messages) {
                if (fleet::can::find_family(id) == nullptr) continue;
                const std::string who = node_name(r, k) + " and ID " + std::to_string(id);
                const bool hears = msg.receivers.count(node_name(r, k)) != 0;
                CHECK_EQUAL_TEXT(hears, route_covers(r.receives, r.receive_count, id, k), who.c_str());
                if (r.vehicles == 0) continue;  // the SIM and the monitor use no acceptance filters
                hal::CanFrame frame;
                frame.id = id;
                bool passes = false;
                for (std::uint8_t j = 0; j < r.receive_count; ++j) passes = passes || hal::filter_accepts(filters[j], frame);
                CHECK_EQUAL_TEXT(hears, passes, who.c_str());
            }
        }
    }
}
