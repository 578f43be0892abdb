#pragma once
// The compiled form of a spec: plain arrays of nodes and postfix operations with 16-bit
// indices, no pointers, trivially copyable (it can live in flash or be memcpy'd). Produced by
// the loader (spec_parser.hpp), evaluated by the engine (engine.hpp). Semantics: README §1.
//
// Layout. Formula f owns nodes [first_node, root] in post-order (children before parents),
// so every child index is smaller than its parent's. A predicate's robustness (e1 - e2 for
// `>=`, e2 - e1 for `<=`) is one postfix expression; variables are binder depths (0 = the
// outermost spatial operator in scope).
#include <cstdint>

#include "monitor/limits.hpp"
#include "monitor/location.hpp"

namespace fleet::monitor {

enum class ExprCode : std::uint8_t {
    Const,  ///< push value
    Attr,   ///< push attribute `attr` of variable `var`
    Dist,   ///< push |pos(var) - pos(var2)|
    Neg,    ///< unary
    Abs,
    Add,    ///< binary: pops b, a; pushes a op b
    Sub,
    Mul,
    Min,
    Max,
    Norm,   ///< sqrt(a^2 + b^2)
};

struct ExprOp {
    ExprCode code = ExprCode::Const;
    std::uint8_t var = 0;   ///< Attr, Dist
    std::uint8_t var2 = 0;  ///< Dist
    Attr attr = Attr::X;    ///< Attr
    float value = 0.0f;     ///< Const
};

/// A postfix expression: ops [begin, begin + len).
struct ExprRef {
    std::uint16_t begin = 0;
    std::uint16_t len = 0;
};

enum class NodeKind : std::uint8_t {
    True,
    False,
    Pred,        ///< expr >= 0
    Not,         ///< child[0]
    And,         ///< child[0], child[1]
    Or,
    Eventually,  ///< F[a,b] child[0]
    Always,      ///< G[a,b] child[0]
    Until,       ///< child[0] U[a,b] child[1]
    Count,       ///< C^count_op over domain of child[0]
    Aggregate,   ///< A^agg_op over domain of expr, threshold expr2
};

enum class CountOp : std::uint8_t { Min, Max, Sum, Avg, AtLeast };  ///< forall, exists, count_sum, count_avg, atleast
enum class AggOp : std::uint8_t { Min, Max, Sum, Avg };
enum class CentreKind : std::uint8_t { None, Var, Point };

constexpr std::uint8_t kNoVar = 0xFF;

/// D = ([d1, d2], tau) around a centre, minus one location (README §1.4).
struct Domain {
    TypeMask types = 0;
    CentreKind centre = CentreKind::None;  ///< None: no distance condition (global domain)
    std::uint8_t centre_var = kNoVar;      ///< CentreKind::Var
    std::uint8_t except_var = kNoVar;      ///< kNoVar: none
    float d1_m = 0.0f;
    float d2_m = 0.0f;                     ///< may be +inf
    float px_m = 0.0f;                     ///< CentreKind::Point
    float py_m = 0.0f;

    /// Independent of the sample and the environment (all locations of the types).
    bool is_static() const { return centre == CentreKind::None && except_var == kNoVar; }
};

struct Node {
    NodeKind kind = NodeKind::True;
    std::uint8_t op = 0;            ///< CountOp or AggOp
    bool ge = true;                 ///< Aggregate: `>=` (else `<=`)
    std::uint8_t depth = 0;         ///< variables in scope at this node; a spatial node binds variable `depth`
    std::uint16_t child[2] = {0, 0};
    std::uint32_t a_ticks = 0;      ///< temporal window [a_ticks, b_ticks] (README §1.5)
    std::uint32_t b_ticks = 0;
    std::uint32_t horizon = 0;      ///< H(node) in ticks (README §1.6)
    ExprRef expr;                   ///< Pred: robustness; Aggregate: body y
    ExprRef expr2;                  ///< Aggregate: threshold c
    float param = 0.0f;             ///< Count: c of count_sum/count_avg, k of atleast
    Domain domain;                  ///< Count, Aggregate
    bool temporal_below = false;    ///< this node or a descendant is F, G or U
    std::uint32_t line = 0;         ///< source position, for diagnostics
    std::uint32_t col = 0;
};

struct FormulaInfo {
    char name[kNameLen] = {};
    std::uint16_t first_node = 0;
    std::uint16_t root = 0;
    std::uint32_t horizon = 0;  ///< H(root) in ticks
    std::uint32_t line = 0;
};

struct CompiledSpec {
    float period_s = 0.0f;  ///< sample period T the intervals were converted with
    std::uint16_t node_count = 0;
    std::uint16_t op_count = 0;
    std::uint8_t formula_count = 0;
    Node nodes[kMaxNodes];
    ExprOp ops[kMaxExprOps];
    FormulaInfo formulas[kMaxFormulas];

    /// Index of the formula called `name`, or -1.
    int find(const char* name) const;
};

}  // namespace fleet::monitor
