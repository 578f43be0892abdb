// The spec loader: the shipped specs load, precedence is as GRAMMAR.md says, and every kind
// of mistake is reported once, with file, line and column, and leaves nothing loaded.
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "CppUTest/TestHarness.h"
#include "harness.hpp"
#include "io/read_file.hpp"
#include "monitor/engine.hpp"
#include "monitor/spec_parser.hpp"

using namespace fleet::monitor;
using namespace fleet::monitor::testing;

namespace {

std::string read_file(const std::string& path) {
    std::string text;
    CHECK_TEXT(fleet::sim::read_file(path, text), path.c_str());
    return text;
}

// Loads `text` as file "specs/x.sastl" and returns the formatted error ("" when it loads).
std::string load_error(const std::string& text, float period_s = 1.0f) {
    auto spec = std::make_unique<CompiledSpec>();
    LoadError err;
    if (load_spec(text.data(), text.size(), period_s, *spec, err) == LoadStatus::Ok) return "";
    CHECK_EQUAL(0, spec->formula_count);  // a failed load leaves nothing behind
    char buf[192];
    return err.format("specs/x.sastl", buf, sizeof buf);
}

LoadStatus load_status(const std::string& text, float period_s = 1.0f) {
    auto spec = std::make_unique<CompiledSpec>();
    LoadError err;
    return load_spec(text.data(), text.size(), period_s, *spec, err);
}

// Node kinds, children and windows of a loaded one-formula spec, as text.
std::string shape(const std::string& formula) {
    auto spec = std::make_unique<CompiledSpec>();
    std::string err;
    if (!compile("formula p = " + formula, 1.0f, *spec, err)) return "error: " + err;
    std::string s;
    for (std::uint16_t i = 0; i < spec->node_count; ++i) {
        const Node& n = spec->nodes[i];
        s += std::to_string(static_cast<int>(n.kind)) + "(" + std::to_string(n.child[0]) + "," +
             std::to_string(n.child[1]) + "," + std::to_string(n.a_ticks) + "," + std::to_string(n.b_ticks) + ")";
        for (std::uint16_t k = 0; k < n.expr.len; ++k) s += "o" + std::to_string(static_cast<int>(spec->ops[n.expr.begin + k].code));
        s += " ";
    }
    return s;
}

}  // namespace

TEST_GROUP(MonitorParser){};

TEST(MonitorParser, ShippedSpecsLoadWithTheirHorizons) {
    const std::string text = read_file(std::string(FLEET_SPECS_DIR) + "/phi.sastl");
    CHECK(!text.empty());
    auto spec = std::make_unique<CompiledSpec>();
    std::string err;
    CHECK_TEXT(compile(text, 0.1f, *spec, err), err.c_str());
    LONGS_EQUAL(8, spec->formula_count);
    const char* names[] = {"phi1", "phi1_exists", "phi2", "phi2_alg1", "phi3", "phi4", "phi4_stay", "ugv_separation"};
    for (const char* n : names) CHECK_TEXT(spec->find(n) >= 0, n);
    // Horizons in ticks at 0.1 s: t_c = 1000, t_f = 2000, t_f + t_hold = 2200 (README §1.6).
    LONGS_EQUAL(1000, spec->formulas[spec->find("phi1")].horizon);
    LONGS_EQUAL(1000, spec->formulas[spec->find("phi2")].horizon);
    LONGS_EQUAL(2000, spec->formulas[spec->find("phi3")].horizon);
    LONGS_EQUAL(2000, spec->formulas[spec->find("phi4")].horizon);
    LONGS_EQUAL(2200, spec->formulas[spec->find("phi4_stay")].horizon);
    // The same file at 1 s.
    CHECK_TEXT(compile(text, 1.0f, *spec, err), err.c_str());
    LONGS_EQUAL(200, spec->formulas[spec->find("phi3")].horizon);
}

TEST(MonitorParser, IntervalsSnapToSamples) {
    auto spec = std::make_unique<CompiledSpec>();
    std::string err;
    // 100 s / 0.1 s is 999.99994 in float: snapped to 1000. 0.25 s at 0.1 s: [3, 2] ticks is empty.
    CHECK(compile("formula p = F[0.3, 100] true", 0.1f, *spec, err));
    LONGS_EQUAL(3, spec->nodes[spec->formulas[0].root].a_ticks);
    LONGS_EQUAL(1000, spec->nodes[spec->formulas[0].root].b_ticks);
    CHECK(compile("formula p = G[0.05, 0.39] true", 0.1f, *spec, err));  // ceil 0.5 -> 1, floor 3.9 -> 3
    LONGS_EQUAL(1, spec->nodes[spec->formulas[0].root].a_ticks);
    LONGS_EQUAL(3, spec->nodes[spec->formulas[0].root].b_ticks);
    STRCMP_EQUAL("specs/x.sastl:1:14: the time interval holds no sample at this sample period",
                 load_error("formula p = F[0.21, 0.29] true", 0.1f).c_str());
}

TEST(MonitorParser, PrecedenceAsInTheGrammar) {
    // not binds tighter than and, and tighter than or; comparisons tighter than not.
    STRCMP_EQUAL(shape("((not (1 >= 0)) and (2 >= 0)) or (3 >= 0)").c_str(),
                 shape("not 1 >= 0 and 2 >= 0 or 3 >= 0").c_str());
    // F/G take one prefix operand; U binds tighter than and.
    STRCMP_EQUAL(shape("(F[0, 1] (1 >= 0)) and ((2 >= 0) U[0, 2] (3 >= 0))").c_str(),
                 shape("F[0, 1] 1 >= 0 and 2 >= 0 U[0, 2] 3 >= 0").c_str());
    // A quantifier's body extends as far as possible.
    STRCMP_EQUAL(shape("forall b in ugv: ((b.x >= 0) or (b.y >= 0))").c_str(),
                 shape("forall b in ugv: b.x >= 0 or b.y >= 0").c_str());
    // Arithmetic: * before + and -, left associative; parentheses may wrap expressions.
    STRCMP_EQUAL(shape("((1 - 2) - (3 * 4)) >= 0").c_str(), shape("1 - 2 - 3 * 4 >= 0").c_str());
    STRCMP_EQUAL(shape("1 + 2 * 3 >= 0").c_str(), shape("7 >= 0").c_str());  // constants fold
}

TEST(MonitorParser, SyntaxErrorsPointAtTheToken) {
    STRCMP_EQUAL("specs/x.sastl:1:20: expected ']', found 'p'", load_error("formula p = F[0, 1 p >= 0").c_str());
    STRCMP_EQUAL("specs/x.sastl:2:9: expected '=', found 'F'", load_error("# a comment\nconst c F").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:15: malformed token '>' (comparisons are '>=' and '<=')",
                 load_error("formula p = 1 > 0").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:1: expected 'formula' or 'const', found 'phi'", load_error("phi = 1 >= 0").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:20: unexpected 'true' after the formula",
                 load_error("formula p = 1 >= 0 true").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:13: malformed token '3x'", load_error("formula p = 3x >= 0").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:17: unexpected 'F' (expected '[' after it)", load_error("formula p = 1 + F >= 0").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:12: the spec defines no formula", load_error("const a = 1").c_str());
}

TEST(MonitorParser, NameAndTypeErrorsPointAtTheName) {
    STRCMP_EQUAL("specs/x.sastl:3:33: unknown type 'uavs' (uav, ugv, signal, obstacle, target, any)",
                 load_error("const r = 1\n\nformula p = F[0, r] forall b in uavs: b.x >= 0").c_str());
    STRCMP_EQUAL("specs/x.sastl:2:22: attribute 'r' is not defined for type 'uav' (variable 'b')",
                 load_error("formula p =\n  forall b in uav: b.r >= 0").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:41: attribute 'sigma' is not defined for type 'ugv' (variable 'b')",
                 load_error("formula p = forall b in signal | ugv: b.sigma >= 0").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:32: unknown attribute 'z' (x, y, cx, cy, tx, ty, sigma, r)",
                 load_error("formula p = forall b in ugv: b.z >= 0").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:13: unknown name 'speed'", load_error("formula p = speed >= 0").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:38: unknown variable 'c'", load_error("formula p = forall b in ugv: dist(b, c) >= 0").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:30: 'b' is a location: use b.x, b.y or dist(b, ...)",
                 load_error("formula p = forall b in ugv: b >= 0").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:13: expected a formula, found an expression (compare it, e.g. '>= 0')",
                 load_error("formula p = 3 + 4").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:13: expected an expression, found a formula",
                 load_error("formula p = (true) + 1 >= 0").c_str());
    STRCMP_EQUAL("specs/x.sastl:2:9: formula 'p' is already defined",
                 load_error("formula p = true\nformula p = false").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:37: variable 'b' is already bound",
                 load_error("formula p = forall b in ugv: forall b in uav: b.x >= 0").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:29: 'within' outside any spatial operator needs 'of <variable>' or 'of (x, y)'",
                 load_error("formula p = forall b in ugv within [0, 5]: b.x >= 0").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:9: 'and' is a keyword", load_error("formula and = true").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:14: a time interval needs 0 <= a <= b < inf (seconds)",
                 load_error("formula p = G[5, 1] true").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:36: a distance interval needs 0 <= d1 <= d2 (d2 may be inf)",
                 load_error("formula p = forall b in ugv within [3, 1] of (0, 0): true").c_str());
    STRCMP_EQUAL("specs/x.sastl:1:34: '/' is only allowed between constants",
                 load_error("formula p = forall b in ugv: b.x / 2 >= 0").c_str());
}

TEST(MonitorParser, OverCapacityIsALoadError) {
    // More formula nodes than kMaxNodes.
    std::string big;
    for (int f = 0; f < kMaxFormulas; ++f) {
        big += "formula f" + std::to_string(f) + " = 1 >= 0";
        for (int i = 0; i < 5; ++i) big += " or 1 >= 0";  // 11 nodes each
        big += "\n";
    }
    STRCMP_EQUAL("specs/x.sastl:12:57: more than 128 formula nodes", load_error(big).c_str());
    LONGS_EQUAL(static_cast<int>(LoadStatus::Capacity), static_cast<int>(load_status(big)));
    // More formulas than kMaxFormulas: the 13th name is reported.
    std::string many;
    for (int i = 0; i <= kMaxFormulas; ++i) many += "formula f" + std::to_string(i) + " = true\n";
    STRCMP_EQUAL("specs/x.sastl:13:9: more than 12 formulas", load_error(many).c_str());
    // Spatial operators nested deeper than kMaxBinderDepth.
    STRCMP_EQUAL("specs/x.sastl:1:88: more than 4 nested spatial operators",
                 load_error("formula p = forall a in uav: forall b in uav: forall c in uav: forall d in uav: forall e in uav: true")
                     .c_str());
    // An expression needing more than kMaxExprStack values: min(b.x, min(b.x, ...)).
    std::string deep = "formula p = forall b in uav: ";
    for (int i = 0; i <= kMaxExprStack; ++i) deep += "min(b.x, ";
    deep += "b.x" + std::string(kMaxExprStack + 1, ')') + " >= 0";
    CHECK_TEXT(load_error(deep).find("expression needs more than 16 stack entries") != std::string::npos,
               load_error(deep).c_str());
    // Parentheses nested beyond the parser's guard.
    std::string parens = "formula p = " + std::string(60, '(') + "1 >= 0" + std::string(60, ')');
    CHECK(load_error(parens).find("nesting deeper than") != std::string::npos);
    // A window longer than kMaxWindowTicks samples.
    STRCMP_EQUAL("specs/x.sastl:1:14: time interval longer than 1048576 samples",
                 load_error("formula p = F[0, 1e6] true", 0.1f).c_str());
    // More constants than kMaxConstants.
    std::string consts;
    for (int i = 0; i <= kMaxConstants; ++i) consts += "const c" + std::to_string(i) + " = 1\n";
    STRCMP_EQUAL("specs/x.sastl:33:7: more than 32 constants", load_error(consts + "formula p = true").c_str());
    // A name longer than the compiled form stores.
    CHECK(load_error("formula " + std::string(30, 'n') + " = true").find("name longer than 23 characters") !=
          std::string::npos);
}

TEST(MonitorParser, EngineRejectsWhatItCannotHold) {
    auto spec = std::make_unique<CompiledSpec>();
    std::string err;
    CHECK(compile("formula p = forall a in any: forall b in any: forall c in any: F[0, 1] dist(a, b) >= dist(b, c)", 1.0f,
                  *spec, err));
    Population full;
    for (auto& c : full.count) c = kMaxPerType;
    auto engine = std::make_unique<Engine>();
    Cell cells[64];
    // 160^3 instances of the F node: more than kMaxInstances.
    LONGS_EQUAL(static_cast<int>(EngineStatus::TooManyInstances), static_cast<int>(engine->begin(*spec, full, cells, 64)));
    // A spec that fits in instances but not in the caller's cells says how many it needs.
    CHECK(compile("formula p = forall u in uav: G[0, 50] u.x >= 0", 1.0f, *spec, err));
    Population pop;
    pop.count[0] = 20;
    LONGS_EQUAL(static_cast<int>(EngineStatus::CellsTooFew), static_cast<int>(engine->begin(*spec, pop, cells, 64)));
    CHECK(engine->cells_required() > 20u * 2u * 51u);
    Population bad;
    bad.count[1] = kMaxPerType + 1;
    LONGS_EQUAL(static_cast<int>(EngineStatus::BadPopulation), static_cast<int>(engine->begin(*spec, bad, cells, 64)));
}
