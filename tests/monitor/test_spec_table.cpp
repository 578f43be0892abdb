// tools/spec_table: the compiled spec written as a C++ constant (what the flash images hold
// in .rodata) equals, field by field and bit for bit, what load_spec() builds at run time
// from the same text - for the whole of specs/phi.sastl and for a formula subset.
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "io/read_file.hpp"
#include "monitor/compiled_spec.hpp"
#include "monitor/spec_parser.hpp"
#include "scenario/spec_text.hpp"
#include "CppUTest/TestHarness.h"

namespace fleet::generated {
extern const monitor::CompiledSpec kSpecTableAll;
extern const monitor::CompiledSpec kSpecTableSubset;
}  // namespace fleet::generated

using namespace fleet::monitor;

namespace {

std::unique_ptr<CompiledSpec> runtime(const char* formulas) {
    std::string source;
    CHECK_TRUE(fleet::sim::read_file(std::string(FLEET_SPECS_DIR) + "/phi.sastl", source));
    std::string text = fleet::sim::with_constants(source, {{"t_c", 60}, {"t_f", 110}, {"r_s", 40}});
    if (formulas != nullptr) text = fleet::sim::with_formulas(text, {"phi1", "phi3", "ugv_separation"});
    auto spec = std::make_unique<CompiledSpec>();
    LoadError err;
    CHECK(load_spec(text.data(), text.size(), 0.1f, *spec, err) == LoadStatus::Ok);
    return spec;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void check_equal(const CompiledSpec& want, const CompiledSpec& got) {
    CHECK(same_bits(want.period_s, got.period_s));
    LONGS_EQUAL(want.node_count, got.node_count);
    LONGS_EQUAL(want.op_count, got.op_count);
    LONGS_EQUAL(want.formula_count, got.formula_count);
    for (std::uint16_t i = 0; i < want.node_count; ++i) {
        const Node& a = want.nodes[i];
        const Node& b = got.nodes[i];
        CHECK(a.kind == b.kind);
        LONGS_EQUAL(a.op, b.op);
        CHECK(a.ge == b.ge);
        LONGS_EQUAL(a.depth, b.depth);
        LONGS_EQUAL(a.child[0], b.child[0]);
        LONGS_EQUAL(a.child[1], b.child[1]);
        LONGS_EQUAL(a.a_ticks, b.a_ticks);
        LONGS_EQUAL(a.b_ticks, b.b_ticks);
        LONGS_EQUAL(a.horizon, b.horizon);
        LONGS_EQUAL(a.expr.begin, b.expr.begin);
        LONGS_EQUAL(a.expr.len, b.expr.len);
        LONGS_EQUAL(a.expr2.begin, b.expr2.begin);
        LONGS_EQUAL(a.expr2.len, b.expr2.len);
        CHECK(same_bits(a.param, b.param));
        LONGS_EQUAL(a.domain.types, b.domain.types);
        CHECK(a.domain.centre == b.domain.centre);
        LONGS_EQUAL(a.domain.centre_var, b.domain.centre_var);
        LONGS_EQUAL(a.domain.except_var, b.domain.except_var);
        CHECK(same_bits(a.domain.d1_m, b.domain.d1_m));
        CHECK(same_bits(a.domain.d2_m, b.domain.d2_m));
        CHECK(same_bits(a.domain.px_m, b.domain.px_m));
        CHECK(same_bits(a.domain.py_m, b.domain.py_m));
        CHECK(a.temporal_below == b.temporal_below);
        LONGS_EQUAL(a.line, b.line);
        LONGS_EQUAL(a.col, b.col);
    }
    for (std::uint16_t i = 0; i < want.op_count; ++i) {
        CHECK(want.ops[i].code == got.ops[i].code);
        LONGS_EQUAL(want.ops[i].var, got.ops[i].var);
        LONGS_EQUAL(want.ops[i].var2, got.ops[i].var2);
        CHECK(want.ops[i].attr == got.ops[i].attr);
        CHECK(same_bits(want.ops[i].value, got.ops[i].value));
    }
    for (std::uint8_t f = 0; f < want.formula_count; ++f) {
        STRCMP_EQUAL(want.formulas[f].name, got.formulas[f].name);
        LONGS_EQUAL(want.formulas[f].first_node, got.formulas[f].first_node);
        LONGS_EQUAL(want.formulas[f].root, got.formulas[f].root);
        LONGS_EQUAL(want.formulas[f].horizon, got.formulas[f].horizon);
        LONGS_EQUAL(want.formulas[f].line, got.formulas[f].line);
    }
}

}  // namespace

TEST_GROUP(SpecTable){};

TEST(SpecTable, WholeSpecEqualsTheRuntimeLoad) {
    const auto want = runtime(nullptr);
    LONGS_EQUAL(8, want->formula_count);
    check_equal(*want, fleet::generated::kSpecTableAll);
}

TEST(SpecTable, FormulaSubsetEqualsTheRuntimeLoad) {
    const auto want = runtime("subset");
    LONGS_EQUAL(3, want->formula_count);
    STRCMP_EQUAL("ugv_separation", fleet::generated::kSpecTableSubset.formulas[2].name);
    check_equal(*want, fleet::generated::kSpecTableSubset);
}
