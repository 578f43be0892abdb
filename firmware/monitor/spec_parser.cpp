// Recursive-descent loader for GRAMMAR.md. One grammar for formulas and expressions (an item
// is either); kinds are checked where they meet, so "(a.x + 1) >= 0" and "(p or q) and r"
// need no backtracking. Nodes and postfix ops are appended as each construct completes, which
// yields post-order nodes and contiguous expressions for free.
#include "monitor/spec_parser.hpp"

#include <limits>

#include "core/text_buffer.hpp"
#include "monitor/lexer.hpp"
#include "monitor/ticks.hpp"

namespace fleet::monitor {

using core::TextBuffer;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::uint8_t kMaxNesting = 32;  // parser recursion guard: about 0.7 KB of stack per level on the M4

// Every reserved word of GRAMMAR.md; none can name a constant, formula or variable.
const char* const kKeywords[] = {
    "formula", "const",                                       // items
    "not", "and", "or", "F", "G", "U",                        // connectives, temporal operators
    "forall", "exists", "count_sum", "count_avg", "atleast",  // counting C^op
    "min", "max", "sum", "avg",                               // aggregation A^op (and min/max calls)
    "in", "within", "of", "except",                           // domains
    "true", "false", "inf", "dist", "norm", "abs",            // atoms and functions
    "uav", "ugv", "signal", "obstacle", "target", "any"};     // location types

struct TypeName {
    const char* name;
    TypeMask mask;
};
const TypeName kTypeNames[] = {{"uav", type_bit(LocType::Uav)},
                               {"ugv", type_bit(LocType::Ugv)},
                               {"signal", type_bit(LocType::Signal)},
                               {"obstacle", type_bit(LocType::Obstacle)},
                               {"target", type_bit(LocType::Target)},
                               {"any", kAllTypes}};

/// A parsed construct: a formula node, or an expression occupying ops [begin, op_count).
struct Item {
    bool formula = false;
    std::uint16_t node = 0;
    std::uint16_t begin = 0;
    std::uint32_t line = 0;  // 32-bit: a long spec never wraps its positions
    std::uint32_t col = 0;
};

struct Var {
    const char* name = nullptr;
    std::uint16_t len = 0;
    TypeMask types = 0;
};

struct Constant {
    char name[kNameLen] = {};
    float value = 0.0f;
};

bool same(const char* a, std::uint16_t alen, const char* b) {
    std::uint16_t i = 0;
    for (; i < alen; ++i)
        if (b[i] != a[i]) return false;
    return b[i] == '\0';
}

class Parser {
public:
    Parser(const char* text, std::size_t len, float period_s, CompiledSpec& out, LoadError& err)
        : lex_(text, len), period_s_(period_s), out_(out), err_(err) {
        tok_ = lex_.next();
        next_ = lex_.next();
    }

    bool run();

private:
    // --- tokens and errors ---
    void advance() {
        tok_ = next_;
        next_ = lex_.next();
    }
    TextBuffer error(LoadStatus s, std::uint32_t line, std::uint32_t col) {
        if (err_.status != LoadStatus::Ok) return TextBuffer(scratch_, sizeof scratch_);  // keep the first
        err_.status = s;
        err_.line = line;
        err_.col = col;
        return TextBuffer(err_.message, sizeof err_.message);
    }
    TextBuffer error(LoadStatus s, const Token& at) { return error(s, at.line, at.col); }
    bool unexpected(const char* expected) {
        TextBuffer m = error(LoadStatus::Syntax, tok_);
        m.add("expected ").add(expected).add(", found ");
        describe(m, tok_);
        return false;
    }
    static void describe(TextBuffer& m, const Token& t) {
        if (t.kind == Tok::End) {
            m.add("end of file");
        } else {
            m.add("'").add(t.text, t.len).add("'");
        }
    }
    bool expect(Tok kind, const char* what) {
        if (tok_.kind != kind) return unexpected(what);
        advance();
        return true;
    }
    bool expect_word(const char* word, const char* what) {
        if (!tok_.is(word)) return unexpected(what);
        advance();
        return true;
    }
    bool malformed() {
        TextBuffer m = error(LoadStatus::Syntax, tok_);
        m.add("malformed token '").add(tok_.text, tok_.len).add("'");
        if (tok_.text[0] == '>' || tok_.text[0] == '<') m.add(" (comparisons are '>=' and '<=')");
        return false;
    }
    static bool is_keyword(const Token& t) {
        for (const char* k : kKeywords)
            if (t.is(k)) return true;
        return false;
    }

    // --- names ---
    bool new_name(const char* what, Token& name);
    int find_var(const Token& t) const {
        for (int i = depth_ - 1; i >= 0; --i)
            if (equal(vars_[i], t)) return i;
        return -1;
    }
    static bool equal(const Var& v, const Token& t) {
        if (v.len != t.len) return false;
        for (std::uint16_t i = 0; i < t.len; ++i)
            if (v.name[i] != t.text[i]) return false;
        return true;
    }
    int find_const(const Token& t) const {
        for (std::uint8_t i = 0; i < const_count_; ++i)
            if (same(t.text, t.len, constants_[i].name)) return i;
        return -1;
    }
    bool var_ref(int& var);

    // --- emission ---
    bool emit_op(const ExprOp& op, const Token& at);
    bool emit_node(Node n, std::uint8_t children, const Token& at, Item& out);
    bool check_stack(std::uint16_t begin, std::uint16_t end, const Token& at);
    bool single_const(const Item& it) const {
        return !it.formula && it.begin + 1u == out_.op_count && out_.ops[it.begin].code == ExprCode::Const;
    }
    bool need_expr(const Item& it) {
        if (!it.formula) return true;
        error(LoadStatus::Type, it.line, it.col).add("expected an expression, found a formula");
        return false;
    }
    bool need_formula(const Item& it) {
        if (it.formula) return true;
        error(LoadStatus::Type, it.line, it.col).add("expected a formula, found an expression (compare it, e.g. '>= 0')");
        return false;
    }
    Item expr_item(const Token& at) const {
        Item it;
        it.begin = out_.op_count;
        it.line = at.line;
        it.col = at.col;
        return it;
    }

    // --- grammar ---
    bool const_item();
    bool formula_item();
    bool const_expr(float& v);
    bool const_term(float& v);
    bool const_factor(float& v);
    bool time_interval(std::uint32_t& a, std::uint32_t& b);
    bool types(TypeMask& m);
    bool type_term(TypeMask& m);
    bool binder(Var& v, Domain& d);
    bool connective_chain(Item& it, const char* keyword, NodeKind kind, bool (Parser::*operand)(Item&));
    bool or_f(Item& it);
    bool and_f(Item& it);
    bool until_f(Item& it);
    bool prefix(Item& it);
    bool quantifier(Item& it);
    bool aggregate(Item& it);
    bool comparison(Item& it);
    bool sum(Item& it);
    bool product(Item& it);
    bool unary(Item& it);
    bool primary(Item& it);
    bool call(Item& it);
    bool binary(Item& left, const Item& right, ExprCode code, const Token& at);

    Lexer lex_;
    Token tok_;
    Token next_;
    float period_s_;
    CompiledSpec& out_;
    LoadError& err_;
    char scratch_[8] = {};
    std::uint8_t nesting_ = 0;
    Var vars_[kMaxBinderDepth];
    std::uint8_t depth_ = 0;
    Constant constants_[kMaxConstants];
    std::uint8_t const_count_ = 0;
    std::uint8_t height_[kMaxNodes] = {};
};

/// Bounds the recursion of the parser (and so its stack) on adversarial nesting.
class NestGuard {
public:
    NestGuard(std::uint8_t& n) : n_(n) { ++n_; }
    ~NestGuard() { --n_; }
    NestGuard(const NestGuard&) = delete;
    NestGuard& operator=(const NestGuard&) = delete;
    bool ok() const { return n_ <= kMaxNesting; }

private:
    std::uint8_t& n_;
};

bool Parser::run() {
    if (!(period_s_ > 0.0f) || !(period_s_ < kInf)) {
        error(LoadStatus::Range, 1, 1).add("the sample period must be positive and finite");
        return false;
    }
    out_.period_s = period_s_;
    while (tok_.kind != Tok::End) {
        if (tok_.kind == Tok::Semicolon) {
            advance();
        } else if (tok_.is("const")) {
            if (!const_item()) return false;
        } else if (tok_.is("formula")) {
            if (!formula_item()) return false;
        } else {
            return unexpected("'formula' or 'const'");
        }
    }
    if (out_.formula_count == 0) {
        error(LoadStatus::Syntax, tok_).add("the spec defines no formula");
        return false;
    }
    return true;
}

bool Parser::new_name(const char* what, Token& name) {
    if (tok_.kind != Tok::Ident) return unexpected(what);
    name = tok_;
    if (is_keyword(name)) {
        error(LoadStatus::Name, name).add("'").add(name.text, name.len).add("' is a keyword");
        return false;
    }
    if (name.len >= kNameLen) {
        error(LoadStatus::Capacity, name).add("name longer than ").add(kNameLen - 1u).add(" characters");
        return false;
    }
    advance();
    return true;
}

bool Parser::const_item() {
    advance();
    Token name;
    if (!new_name("a constant name", name)) return false;
    if (find_const(name) >= 0) {
        error(LoadStatus::Name, name).add("constant '").add(name.text, name.len).add("' is already defined");
        return false;
    }
    if (const_count_ >= kMaxConstants) {
        error(LoadStatus::Capacity, name).add("more than ").add(kMaxConstants).add(" constants");
        return false;
    }
    if (!expect(Tok::Assign, "'='")) return false;
    float v = 0.0f;
    if (!const_expr(v)) return false;
    Constant& c = constants_[const_count_++];
    for (std::uint16_t i = 0; i < name.len; ++i) c.name[i] = name.text[i];
    c.name[name.len] = '\0';
    c.value = v;
    return true;
}

bool Parser::formula_item() {
    advance();
    Token name;
    if (!new_name("a formula name", name)) return false;
    for (std::uint8_t i = 0; i < out_.formula_count; ++i) {
        if (same(name.text, name.len, out_.formulas[i].name)) {
            error(LoadStatus::Name, name).add("formula '").add(name.text, name.len).add("' is already defined");
            return false;
        }
    }
    if (out_.formula_count >= kMaxFormulas) {
        error(LoadStatus::Capacity, name).add("more than ").add(kMaxFormulas).add(" formulas");
        return false;
    }
    if (!expect(Tok::Assign, "'='")) return false;
    const std::uint16_t first = out_.node_count;
    const Token start = tok_;
    Item it;
    if (!or_f(it)) return false;
    if (!need_formula(it)) return false;
    if (tok_.kind != Tok::End && tok_.kind != Tok::Semicolon && !tok_.is("formula") && !tok_.is("const")) {
        TextBuffer m = error(LoadStatus::Syntax, tok_);
        m.add("unexpected ");
        describe(m, tok_);
        m.add(" after the formula");
        return false;
    }
    FormulaInfo& f = out_.formulas[out_.formula_count++];
    for (std::uint16_t i = 0; i < name.len; ++i) f.name[i] = name.text[i];
    f.name[name.len] = '\0';
    f.first_node = first;
    f.root = it.node;
    f.horizon = out_.nodes[it.node].horizon;
    f.line = start.line;
    return true;
}

// ---------------------------------------------------------------- constant expressions

bool Parser::const_expr(float& v) {
    if (!const_term(v)) return false;
    while (tok_.kind == Tok::Plus || tok_.kind == Tok::Minus) {
        const bool plus = tok_.kind == Tok::Plus;
        advance();
        float r = 0.0f;
        if (!const_term(r)) return false;
        v = plus ? v + r : v - r;
    }
    return true;
}

bool Parser::const_term(float& v) {
    if (!const_factor(v)) return false;
    while (tok_.kind == Tok::Star || tok_.kind == Tok::Slash) {
        const Token op = tok_;
        advance();
        float r = 0.0f;
        if (!const_factor(r)) return false;
        if (op.kind == Tok::Slash && r == 0.0f) {
            error(LoadStatus::Range, op).add("division by zero");
            return false;
        }
        v = op.kind == Tok::Star ? v * r : v / r;
    }
    return true;
}

bool Parser::const_factor(float& v) {
    NestGuard guard(nesting_);
    if (!guard.ok()) {
        error(LoadStatus::Capacity, tok_).add("nesting deeper than ").add(kMaxNesting);
        return false;
    }
    if (tok_.kind == Tok::Minus) {
        advance();
        if (!const_factor(v)) return false;
        v = -v;
        return true;
    }
    if (tok_.kind == Tok::Number) {
        v = tok_.number;
        advance();
        return true;
    }
    if (tok_.kind == Tok::LParen) {
        advance();
        if (!const_expr(v)) return false;
        return expect(Tok::RParen, "')'");
    }
    if (tok_.is("inf")) {
        v = kInf;
        advance();
        return true;
    }
    if (tok_.kind == Tok::Ident && !is_keyword(tok_)) {
        const int c = find_const(tok_);
        if (c < 0) {
            TextBuffer m = error(LoadStatus::Name, tok_);
            if (find_var(tok_) >= 0) {
                m.add("'").add(tok_.text, tok_.len).add("' is a location, not a constant");
            } else {
                m.add("unknown constant '").add(tok_.text, tok_.len).add("'");
            }
            return false;
        }
        v = constants_[c].value;
        advance();
        return true;
    }
    if (tok_.kind == Tok::Invalid) return malformed();
    return unexpected("a number or a constant");
}

bool Parser::time_interval(std::uint32_t& a, std::uint32_t& b) {
    const Token open = tok_;
    if (!expect(Tok::LBracket, "'[' (a time interval in seconds)")) return false;
    float lo = 0.0f;
    float hi = 0.0f;
    if (!const_expr(lo)) return false;
    if (!expect(Tok::Comma, "','")) return false;
    if (!const_expr(hi)) return false;
    if (!expect(Tok::RBracket, "']'")) return false;
    if (!(lo >= 0.0f) || !(hi >= lo) || !(hi < kInf)) {
        error(LoadStatus::Range, open).add("a time interval needs 0 <= a <= b < inf (seconds)");
        return false;
    }
    if (!seconds_to_ticks(lo, period_s_, TickRound::Up, kMaxWindowTicks, a) ||
        !seconds_to_ticks(hi, period_s_, TickRound::Down, kMaxWindowTicks, b)) {
        error(LoadStatus::Capacity, open).add("time interval longer than ").add(kMaxWindowTicks).add(" samples");
        return false;
    }
    if (a > b) {
        error(LoadStatus::Range, open).add("the time interval holds no sample at this sample period");
        return false;
    }
    return true;
}

// ---------------------------------------------------------------- domains

bool Parser::types(TypeMask& m) {
    if (!type_term(m)) return false;
    while (tok_.kind == Tok::Bar) {
        advance();
        TypeMask t = 0;
        if (!type_term(t)) return false;
        m = static_cast<TypeMask>(m | t);
    }
    return true;
}

bool Parser::type_term(TypeMask& m) {
    NestGuard guard(nesting_);
    if (!guard.ok()) {
        error(LoadStatus::Capacity, tok_).add("nesting deeper than ").add(kMaxNesting);
        return false;
    }
    if (tok_.kind == Tok::Bang) {
        advance();
        TypeMask t = 0;
        if (!type_term(t)) return false;
        m = static_cast<TypeMask>(~t & kAllTypes);
        return true;
    }
    if (tok_.kind == Tok::LParen) {
        advance();
        if (!types(m)) return false;
        return expect(Tok::RParen, "')'");
    }
    if (tok_.kind != Tok::Ident) return unexpected("a location type");
    for (const TypeName& t : kTypeNames) {
        if (tok_.is(t.name)) {
            m = t.mask;
            advance();
            return true;
        }
    }
    error(LoadStatus::Name, tok_)
        .add("unknown type '")
        .add(tok_.text, tok_.len)
        .add("' (uav, ugv, signal, obstacle, target, any)");
    return false;
}

bool Parser::var_ref(int& var) {
    if (tok_.kind != Tok::Ident) return unexpected("a variable");
    var = find_var(tok_);
    if (var < 0) {
        error(LoadStatus::Name, tok_).add("unknown variable '").add(tok_.text, tok_.len).add("'");
        return false;
    }
    advance();
    return true;
}

bool Parser::binder(Var& v, Domain& d) {
    const Token at = tok_;
    if (depth_ >= kMaxBinderDepth) {
        error(LoadStatus::Capacity, at).add("more than ").add(kMaxBinderDepth).add(" nested spatial operators");
        return false;
    }
    Token name;
    if (!new_name("a variable name", name)) return false;
    if (find_var(name) >= 0) {
        error(LoadStatus::Name, name).add("variable '").add(name.text, name.len).add("' is already bound");
        return false;
    }
    if (find_const(name) >= 0) {
        error(LoadStatus::Name, name).add("'").add(name.text, name.len).add("' is a constant");
        return false;
    }
    v.name = name.text;
    v.len = name.len;
    if (!expect_word("in", "'in'")) return false;
    const Token types_at = tok_;
    d = Domain{};
    if (!types(d.types)) return false;
    if (d.types == 0) {
        error(LoadStatus::Range, types_at).add("the type set is empty");
        return false;
    }
    v.types = d.types;
    if (tok_.is("within")) {
        const Token within = tok_;
        advance();
        const Token open = tok_;
        if (!expect(Tok::LBracket, "'[' (a distance interval in metres)")) return false;
        if (!const_expr(d.d1_m)) return false;
        if (!expect(Tok::Comma, "','")) return false;
        if (!const_expr(d.d2_m)) return false;
        if (!expect(Tok::RBracket, "']'")) return false;
        if (!(d.d1_m >= 0.0f) || !(d.d1_m < kInf) || !(d.d2_m >= d.d1_m)) {
            error(LoadStatus::Range, open).add("a distance interval needs 0 <= d1 <= d2 (d2 may be inf)");
            return false;
        }
        if (tok_.is("of")) {
            advance();
            if (tok_.kind == Tok::LParen) {
                advance();
                if (!const_expr(d.px_m)) return false;
                if (!expect(Tok::Comma, "','")) return false;
                if (!const_expr(d.py_m)) return false;
                if (!expect(Tok::RParen, "')'")) return false;
                if (!(d.px_m - d.px_m == 0.0f) || !(d.py_m - d.py_m == 0.0f)) {
                    error(LoadStatus::Range, open).add("the centre point must be finite");
                    return false;
                }
                d.centre = CentreKind::Point;
            } else {
                int c = 0;
                if (!var_ref(c)) return false;
                d.centre = CentreKind::Var;
                d.centre_var = static_cast<std::uint8_t>(c);
            }
        } else if (depth_ > 0) {
            d.centre = CentreKind::Var;  // the current location (README §1.4)
            d.centre_var = static_cast<std::uint8_t>(depth_ - 1);
        } else {
            error(LoadStatus::Name, within).add("'within' outside any spatial operator needs 'of <variable>' or 'of (x, y)'");
            return false;
        }
    }
    if (tok_.is("except")) {
        advance();
        int e = 0;
        if (!var_ref(e)) return false;
        d.except_var = static_cast<std::uint8_t>(e);
    }
    return expect(Tok::Colon, "':'");
}

// ---------------------------------------------------------------- emission

bool Parser::emit_op(const ExprOp& op, const Token& at) {
    if (out_.op_count >= kMaxExprOps) {
        error(LoadStatus::Capacity, at).add("more than ").add(kMaxExprOps).add(" expression operations");
        return false;
    }
    out_.ops[out_.op_count++] = op;
    return true;
}

bool Parser::check_stack(std::uint16_t begin, std::uint16_t end, const Token& at) {
    int depth = 0;
    int worst = 0;
    for (std::uint16_t i = begin; i < end; ++i) {
        switch (out_.ops[i].code) {
            case ExprCode::Const:
            case ExprCode::Attr:
            case ExprCode::Dist: ++depth; break;
            case ExprCode::Neg:
            case ExprCode::Abs: break;
            default: --depth; break;
        }
        if (depth > worst) worst = depth;
    }
    if (worst > kMaxExprStack) {
        error(LoadStatus::Capacity, at).add("expression needs more than ").add(kMaxExprStack).add(" stack entries");
        return false;
    }
    return true;
}

bool Parser::emit_node(Node n, std::uint8_t children, const Token& at, Item& out) {
    if (out_.node_count >= kMaxNodes) {
        error(LoadStatus::Capacity, at).add("more than ").add(kMaxNodes).add(" formula nodes");
        return false;
    }
    n.line = at.line;
    n.col = at.col;
    std::uint32_t h0 = children > 0 ? out_.nodes[n.child[0]].horizon : 0;
    std::uint32_t h1 = children > 1 ? out_.nodes[n.child[1]].horizon : 0;
    std::uint8_t height = 0;
    for (std::uint8_t c = 0; c < children; ++c) {
        if (height_[n.child[c]] > height) height = height_[n.child[c]];
        if (out_.nodes[n.child[c]].temporal_below) n.temporal_below = true;
    }
    const std::uint32_t hmax = h0 > h1 ? h0 : h1;
    switch (n.kind) {
        case NodeKind::Eventually:
        case NodeKind::Always:
        case NodeKind::Until:
            n.temporal_below = true;
            n.horizon = n.b_ticks + hmax;
            break;
        default: n.horizon = hmax; break;
    }
    if (n.horizon > kMaxHorizonTicks) {
        error(LoadStatus::Capacity, at).add("formula horizon longer than ").add(kMaxHorizonTicks).add(" samples");
        return false;
    }
    if (height + 1u > kMaxFormulaDepth) {
        error(LoadStatus::Capacity, at).add("formula nested deeper than ").add(kMaxFormulaDepth);
        return false;
    }
    height_[out_.node_count] = static_cast<std::uint8_t>(height + 1u);
    out.formula = true;
    out.node = out_.node_count;
    out.line = at.line;
    out.col = at.col;
    out_.nodes[out_.node_count++] = n;
    return true;
}

bool Parser::binary(Item& left, const Item& right, ExprCode code, const Token& at) {
    // Both constants: fold, so "r_s / 2" or "3 * 10" cost nothing at run time.
    if (single_const(right) && left.begin + 2u == out_.op_count && out_.ops[left.begin].code == ExprCode::Const) {
        const float a = out_.ops[left.begin].value;
        const float b = out_.ops[right.begin].value;
        float v = 0.0f;
        switch (code) {
            case ExprCode::Add: v = a + b; break;
            case ExprCode::Sub: v = a - b; break;
            case ExprCode::Mul: v = a * b; break;
            default: v = a; break;
        }
        out_.ops[left.begin].value = v;
        --out_.op_count;
        return true;
    }
    ExprOp op;
    op.code = code;
    return emit_op(op, at);
}

// ---------------------------------------------------------------- formulas

// A left-associative chain "operand (keyword operand)*" of a Boolean connective.
bool Parser::connective_chain(Item& it, const char* keyword, NodeKind kind, bool (Parser::*operand)(Item&)) {
    if (!(this->*operand)(it)) return false;
    while (tok_.is(keyword)) {
        const Token at = tok_;
        advance();
        Item right;
        if (!(this->*operand)(right)) return false;
        if (!need_formula(it) || !need_formula(right)) return false;
        Node n;
        n.kind = kind;
        n.depth = depth_;
        n.child[0] = it.node;
        n.child[1] = right.node;
        const Item left = it;
        if (!emit_node(n, 2, at, it)) return false;
        it.line = left.line;
        it.col = left.col;
    }
    return true;
}

bool Parser::or_f(Item& it) { return connective_chain(it, "or", NodeKind::Or, &Parser::and_f); }

bool Parser::and_f(Item& it) { return connective_chain(it, "and", NodeKind::And, &Parser::until_f); }

bool Parser::until_f(Item& it) {
    if (!prefix(it)) return false;
    while (tok_.is("U")) {
        const Token at = tok_;
        advance();
        Node n;
        n.kind = NodeKind::Until;
        n.depth = depth_;
        if (!time_interval(n.a_ticks, n.b_ticks)) return false;
        Item right;
        if (!prefix(right)) return false;
        if (!need_formula(it) || !need_formula(right)) return false;
        n.child[0] = it.node;
        n.child[1] = right.node;
        if (!emit_node(n, 2, at, it)) return false;
    }
    return true;
}

bool Parser::prefix(Item& it) {
    NestGuard guard(nesting_);
    if (!guard.ok()) {
        error(LoadStatus::Capacity, tok_).add("nesting deeper than ").add(kMaxNesting);
        return false;
    }
    const Token at = tok_;
    if (tok_.is("not")) {
        advance();
        Item c;
        if (!prefix(c) || !need_formula(c)) return false;
        Node n;
        n.kind = NodeKind::Not;
        n.depth = depth_;
        n.child[0] = c.node;
        return emit_node(n, 1, at, it);
    }
    if (tok_.is("F") || tok_.is("G")) {
        Node n;
        n.kind = tok_.is("F") ? NodeKind::Eventually : NodeKind::Always;
        n.depth = depth_;
        advance();
        if (!time_interval(n.a_ticks, n.b_ticks)) return false;
        Item c;
        if (!prefix(c) || !need_formula(c)) return false;
        n.child[0] = c.node;
        return emit_node(n, 1, at, it);
    }
    if (tok_.is("forall") || tok_.is("exists") || tok_.is("count_sum") || tok_.is("count_avg") || tok_.is("atleast")) {
        return quantifier(it);
    }
    if ((tok_.is("min") || tok_.is("max") || tok_.is("sum") || tok_.is("avg")) && next_.kind == Tok::Ident) {
        return aggregate(it);
    }
    return comparison(it);
}

bool Parser::quantifier(Item& it) {
    const Token at = tok_;
    Node n;
    n.kind = NodeKind::Count;
    n.depth = depth_;
    CountOp op = CountOp::Min;
    if (tok_.is("exists")) op = CountOp::Max;
    if (tok_.is("count_sum")) op = CountOp::Sum;
    if (tok_.is("count_avg")) op = CountOp::Avg;
    if (tok_.is("atleast")) op = CountOp::AtLeast;
    n.op = static_cast<std::uint8_t>(op);
    advance();
    if (op == CountOp::Sum || op == CountOp::Avg || op == CountOp::AtLeast) {
        const Token open = tok_;
        if (!expect(Tok::LParen, "'('")) return false;
        if (!const_expr(n.param)) return false;
        if (!expect(Tok::RParen, "')'")) return false;
        if (!(n.param - n.param == 0.0f)) {
            error(LoadStatus::Range, open).add("the counting parameter must be finite");
            return false;
        }
    }
    Var v;
    if (!binder(v, n.domain)) return false;
    vars_[depth_++] = v;
    Item body;
    const bool ok = or_f(body);
    --depth_;
    if (!ok || !need_formula(body)) return false;
    n.child[0] = body.node;
    return emit_node(n, 1, at, it);
}

bool Parser::aggregate(Item& it) {
    const Token at = tok_;
    Node n;
    n.kind = NodeKind::Aggregate;
    n.depth = depth_;
    AggOp op = AggOp::Min;
    if (tok_.is("max")) op = AggOp::Max;
    if (tok_.is("sum")) op = AggOp::Sum;
    if (tok_.is("avg")) op = AggOp::Avg;
    n.op = static_cast<std::uint8_t>(op);
    advance();
    Var v;
    if (!binder(v, n.domain)) return false;
    vars_[depth_++] = v;
    const Token y_at = tok_;
    Item y;
    const bool ok = sum(y);
    --depth_;
    if (!ok || !need_expr(y)) return false;
    const std::uint16_t y_end = out_.op_count;
    if (tok_.kind != Tok::Ge && tok_.kind != Tok::Le) return unexpected("'>=' or '<=' after the aggregated expression");
    n.ge = tok_.kind == Tok::Ge;
    advance();
    const Token c_at = tok_;
    Item c;
    if (!sum(c) || !need_expr(c)) return false;
    n.expr = ExprRef{y.begin, static_cast<std::uint16_t>(y_end - y.begin)};
    n.expr2 = ExprRef{c.begin, static_cast<std::uint16_t>(out_.op_count - c.begin)};
    if (!check_stack(y.begin, y_end, y_at) || !check_stack(c.begin, out_.op_count, c_at)) return false;
    return emit_node(n, 0, at, it);
}

bool Parser::comparison(Item& it) {
    if (!sum(it)) return false;
    if (tok_.kind == Tok::Invalid) return malformed();
    if (tok_.kind != Tok::Ge && tok_.kind != Tok::Le) return true;
    const Token at = tok_;
    if (!need_expr(it)) return false;
    advance();
    Item right;
    if (!sum(right) || !need_expr(right)) return false;
    // Robustness e1 - e2 for >=, e2 - e1 = -(e1 - e2) (exact in IEEE) for <=.
    ExprOp sub;
    sub.code = ExprCode::Sub;
    if (!emit_op(sub, at)) return false;
    if (at.kind == Tok::Le) {
        ExprOp neg;
        neg.code = ExprCode::Neg;
        if (!emit_op(neg, at)) return false;
    }
    if (!check_stack(it.begin, out_.op_count, at)) return false;
    Node n;
    n.kind = NodeKind::Pred;
    n.depth = depth_;
    n.expr = ExprRef{it.begin, static_cast<std::uint16_t>(out_.op_count - it.begin)};
    const Item left = it;
    if (!emit_node(n, 0, at, it)) return false;
    it.line = left.line;
    it.col = left.col;
    return true;
}

// ---------------------------------------------------------------- expressions

bool Parser::sum(Item& it) {
    if (!product(it)) return false;
    while (tok_.kind == Tok::Plus || tok_.kind == Tok::Minus) {
        const Token at = tok_;
        if (!need_expr(it)) return false;
        advance();
        Item right;
        if (!product(right) || !need_expr(right)) return false;
        if (!binary(it, right, at.kind == Tok::Plus ? ExprCode::Add : ExprCode::Sub, at)) return false;
    }
    return true;
}

bool Parser::product(Item& it) {
    if (!unary(it)) return false;
    while (tok_.kind == Tok::Star || tok_.kind == Tok::Slash) {
        const Token at = tok_;
        if (!need_expr(it)) return false;
        advance();
        Item right;
        if (!unary(right) || !need_expr(right)) return false;
        if (at.kind == Tok::Slash) {
            const bool both_const = single_const(right) && it.begin + 2u == out_.op_count &&
                                    out_.ops[it.begin].code == ExprCode::Const;
            if (!both_const) {
                error(LoadStatus::Type, at).add("'/' is only allowed between constants");
                return false;
            }
            const float d = out_.ops[right.begin].value;
            if (d == 0.0f) {
                error(LoadStatus::Range, at).add("division by zero");
                return false;
            }
            out_.ops[it.begin].value = out_.ops[it.begin].value / d;
            --out_.op_count;
            continue;
        }
        if (!binary(it, right, ExprCode::Mul, at)) return false;
    }
    return true;
}

bool Parser::unary(Item& it) {
    NestGuard guard(nesting_);
    if (!guard.ok()) {
        error(LoadStatus::Capacity, tok_).add("nesting deeper than ").add(kMaxNesting);
        return false;
    }
    if (tok_.kind != Tok::Minus) return primary(it);
    const Token at = tok_;
    advance();
    if (!unary(it) || !need_expr(it)) return false;
    it.line = at.line;
    it.col = at.col;
    if (single_const(it)) {
        out_.ops[it.begin].value = -out_.ops[it.begin].value;
        return true;
    }
    ExprOp neg;
    neg.code = ExprCode::Neg;
    return emit_op(neg, at);
}

bool Parser::primary(Item& it) {
    const Token at = tok_;
    if (tok_.kind == Tok::Number || tok_.is("inf")) {
        it = expr_item(at);
        ExprOp c;
        c.code = ExprCode::Const;
        c.value = tok_.kind == Tok::Number ? tok_.number : kInf;
        advance();
        return emit_op(c, at);
    }
    if (tok_.is("true") || tok_.is("false")) {
        Node n;
        n.kind = tok_.is("true") ? NodeKind::True : NodeKind::False;
        n.depth = depth_;
        advance();
        return emit_node(n, 0, at, it);
    }
    if (tok_.kind == Tok::LParen) {
        advance();
        if (!or_f(it)) return false;
        it.line = at.line;
        it.col = at.col;
        return expect(Tok::RParen, "')'");
    }
    if (tok_.kind == Tok::Bar) {
        advance();
        if (!sum(it) || !need_expr(it)) return false;
        it.line = at.line;
        it.col = at.col;
        if (!expect(Tok::Bar, "'|'")) return false;
        ExprOp abs;
        abs.code = ExprCode::Abs;
        return emit_op(abs, at);
    }
    if (tok_.kind == Tok::Ident) {
        if ((tok_.is("abs") || tok_.is("norm") || tok_.is("min") || tok_.is("max") || tok_.is("dist")) &&
            next_.kind == Tok::LParen) {
            return call(it);
        }
        if (is_keyword(tok_)) {
            TextBuffer m = error(LoadStatus::Syntax, tok_);
            m.add("unexpected '").add(tok_.text, tok_.len).add("'");
            if (tok_.is("F") || tok_.is("G")) m.add(" (expected '[' after it)");
            return false;
        }
        const int var = find_var(tok_);
        if (var >= 0) {
            if (next_.kind != Tok::Dot) {
                error(LoadStatus::Type, tok_)
                    .add("'")
                    .add(tok_.text, tok_.len)
                    .add("' is a location: use ")
                    .add(tok_.text, tok_.len)
                    .add(".x, ")
                    .add(tok_.text, tok_.len)
                    .add(".y or dist(")
                    .add(tok_.text, tok_.len)
                    .add(", ...)");
                return false;
            }
            advance();
            advance();
            if (tok_.kind != Tok::Ident) return unexpected("an attribute name");
            const char* const names[kAttrCount] = {"x", "y", "cx", "cy", "tx", "ty", "sigma", "r"};
            int attr = -1;
            for (std::uint8_t a = 0; a < kAttrCount; ++a)
                if (tok_.is(names[a])) attr = a;
            if (attr < 0) {
                error(LoadStatus::Name, tok_)
                    .add("unknown attribute '")
                    .add(tok_.text, tok_.len)
                    .add("' (x, y, cx, cy, tx, ty, sigma, r)");
                return false;
            }
            const TypeMask has = attr_types(static_cast<Attr>(attr));
            const TypeMask need = vars_[var].types;
            if ((has & need) != need) {
                std::uint8_t missing = 0;
                const unsigned lacking = static_cast<unsigned>(need) & ~static_cast<unsigned>(has);
                while (((lacking >> missing) & 1u) == 0) ++missing;
                error(LoadStatus::Name, tok_)
                    .add("attribute '")
                    .add(tok_.text, tok_.len)
                    .add("' is not defined for type '")
                    .add(type_name(static_cast<LocType>(missing)))
                    .add("' (variable '")
                    .add(vars_[var].name, vars_[var].len)
                    .add("')");
                return false;
            }
            it = expr_item(at);
            ExprOp op;
            op.code = ExprCode::Attr;
            op.var = static_cast<std::uint8_t>(var);
            op.attr = static_cast<Attr>(attr);
            advance();
            return emit_op(op, at);
        }
        const int c = find_const(tok_);
        if (c < 0) {
            error(LoadStatus::Name, tok_).add("unknown name '").add(tok_.text, tok_.len).add("'");
            return false;
        }
        it = expr_item(at);
        ExprOp op;
        op.code = ExprCode::Const;
        op.value = constants_[c].value;
        advance();
        return emit_op(op, at);
    }
    if (tok_.kind == Tok::Invalid) return malformed();
    return unexpected("a formula or an expression");
}

bool Parser::call(Item& it) {
    const Token at = tok_;
    advance();  // name
    advance();  // '('
    it = expr_item(at);
    ExprOp op;
    if (at.is("dist")) {
        int a = 0;
        int b = 0;
        if (!var_ref(a) || !expect(Tok::Comma, "','") || !var_ref(b)) return false;
        op.code = ExprCode::Dist;
        op.var = static_cast<std::uint8_t>(a);
        op.var2 = static_cast<std::uint8_t>(b);
        if (!expect(Tok::RParen, "')'")) return false;
        return emit_op(op, at);
    }
    Item a;
    if (!sum(a) || !need_expr(a)) return false;
    if (at.is("abs")) {
        op.code = ExprCode::Abs;
    } else {
        if (!expect(Tok::Comma, "','")) return false;
        Item b;
        if (!sum(b) || !need_expr(b)) return false;
        op.code = at.is("norm") ? ExprCode::Norm : (at.is("min") ? ExprCode::Min : ExprCode::Max);
    }
    if (!expect(Tok::RParen, "')'")) return false;
    return emit_op(op, at);
}

}  // namespace

int CompiledSpec::find(const char* name) const {
    for (std::uint8_t i = 0; i < formula_count; ++i) {
        const char* a = formulas[i].name;
        const char* b = name;
        while (*a != '\0' && *a == *b) {
            ++a;
            ++b;
        }
        if (*a == *b) return i;
    }
    return -1;
}

const char* LoadError::format(const char* source, char* out, std::size_t out_len) const {
    TextBuffer t(out, out_len);
    t.add(source).add(":").add(line).add(":").add(col).add(": ").add(message);
    return out;
}

LoadStatus load_spec(const char* text, std::size_t len, float period_s, CompiledSpec& out, LoadError& err) {
    err = LoadError{};
    out.node_count = 0;
    out.op_count = 0;
    out.formula_count = 0;
    Parser p(text, len, period_s, out, err);
    if (!p.run()) {
        if (err.status == LoadStatus::Ok) err.status = LoadStatus::Syntax;
        out.node_count = 0;
        out.op_count = 0;
        out.formula_count = 0;
        return err.status;
    }
    return LoadStatus::Ok;
}

}  // namespace fleet::monitor
