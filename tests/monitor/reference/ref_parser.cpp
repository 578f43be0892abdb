// Reference parser: tokens into a vector, recursive descent with backtracking where a '('
// may open a formula or an arithmetic expression. Written for clarity, not for messages.
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <stdexcept>

#include "ref_spec.hpp"

namespace fleet::monitor::ref {
namespace {

struct Tok {
    enum Kind { Ident, Number, Sym, End } kind = End;
    std::string text;
    double number = 0.0;
    int line = 1, col = 1;
};

std::vector<Tok> tokenize(const std::string& s) {
    std::vector<Tok> out;
    int line = 1, col = 1;
    std::size_t i = 0;
    while (i < s.size()) {
        const char c = s[i];
        if (c == '\n') {
            ++line;
            col = 1;
            ++i;
            continue;
        }
        if (std::isspace(static_cast<unsigned char>(c))) {
            ++i;
            ++col;
            continue;
        }
        if (c == '#') {
            while (i < s.size() && s[i] != '\n') ++i;
            continue;
        }
        Tok t;
        t.line = line;
        t.col = col;
        const std::size_t start = i;
        if (std::isdigit(static_cast<unsigned char>(c)) || (c == '.' && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1])))) {
            while (i < s.size() && (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '.')) ++i;
            if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
                std::size_t j = i + 1;
                if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
                if (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) {
                    i = j;
                    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
                }
            }
            t.kind = Tok::Number;
            t.text = s.substr(start, i - start);
            t.number = std::strtod(t.text.c_str(), nullptr);
        } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
            while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_')) ++i;
            t.kind = Tok::Ident;
            t.text = s.substr(start, i - start);
        } else {
            t.kind = Tok::Sym;
            if ((c == '>' || c == '<') && i + 1 < s.size() && s[i + 1] == '=') {
                t.text = s.substr(i, 2);
                i += 2;
            } else {
                t.text = std::string(1, c);
                ++i;
            }
        }
        col += static_cast<int>(i - start);
        out.push_back(t);
    }
    Tok end;
    end.line = line;
    end.col = col;
    out.push_back(end);
    return out;
}

const unsigned kAll = 31u;

class Parser {
public:
    Parser(const std::string& text, double period) : toks_(tokenize(text)), period_(period) {}

    Spec spec() {
        Spec s;
        s.period_s = period_;
        while (peek().kind != Tok::End) {
            if (sym(";")) continue;
            if (word("const")) {
                const std::string name = ident();
                want("=");
                consts_[name] = cexpr();
            } else if (word("formula")) {
                NamedFormula nf;
                nf.name = ident();
                want("=");
                nf.f = formula();
                s.formulas.push_back(std::move(nf));
            } else {
                fail("expected formula or const");
            }
        }
        return s;
    }

private:
    const Tok& peek(std::size_t ahead = 0) const { return toks_[std::min(pos_ + ahead, toks_.size() - 1)]; }
    [[noreturn]] void fail(const std::string& what) const {
        throw std::runtime_error(std::to_string(peek().line) + ":" + std::to_string(peek().col) + ": " + what +
                                 " at '" + peek().text + "'");
    }
    bool is_word(const char* w, std::size_t ahead = 0) const {
        return peek(ahead).kind == Tok::Ident && peek(ahead).text == w;
    }
    bool word(const char* w) {
        if (!is_word(w)) return false;
        ++pos_;
        return true;
    }
    bool is_sym(const char* s, std::size_t ahead = 0) const {
        return peek(ahead).kind == Tok::Sym && peek(ahead).text == s;
    }
    bool sym(const char* s) {
        if (!is_sym(s)) return false;
        ++pos_;
        return true;
    }
    void want(const char* s) {
        if (!sym(s)) fail(std::string("expected ") + s);
    }
    std::string ident() {
        if (peek().kind != Tok::Ident) fail("expected a name");
        return toks_[pos_++].text;
    }

    // constant expressions (double)
    double cexpr() {
        double v = cterm();
        for (;;) {
            if (sym("+")) v += cterm();
            else if (sym("-")) v -= cterm();
            else return v;
        }
    }
    double cterm() {
        double v = cfactor();
        for (;;) {
            if (sym("*")) v *= cfactor();
            else if (sym("/")) v /= cfactor();
            else return v;
        }
    }
    double cfactor() {
        if (sym("-")) return -cfactor();
        if (sym("(")) {
            const double v = cexpr();
            want(")");
            return v;
        }
        if (peek().kind == Tok::Number) return toks_[pos_++].number;
        if (word("inf")) return std::numeric_limits<double>::infinity();
        const std::string n = ident();
        const auto it = consts_.find(n);
        if (it == consts_.end()) fail("unknown constant " + n);
        return it->second;
    }

    // README §1.5
    long ticks(double seconds, bool up) const {
        const double q = seconds / period_;
        const double nearest = std::floor(q + 0.5);
        if (std::fabs(q - nearest) <= 1e-4 * std::max(1.0, q)) return static_cast<long>(nearest);
        return static_cast<long>(up ? std::ceil(q) : std::floor(q));
    }
    void interval(Formula& f) {
        want("[");
        f.a_s = cexpr();
        want(",");
        f.b_s = cexpr();
        want("]");
        f.ka = ticks(f.a_s, true);
        f.kb = ticks(f.b_s, false);
        if (f.ka > f.kb) fail("empty interval");
    }

    unsigned type_set() {
        unsigned m = type_term();
        while (sym("|")) m |= type_term();
        return m;
    }
    unsigned type_term() {
        if (sym("!")) return ~type_term() & kAll;
        if (sym("(")) {
            const unsigned m = type_set();
            want(")");
            return m;
        }
        static const char* const names[] = {"uav", "ugv", "signal", "obstacle", "target"};
        const std::string n = ident();
        if (n == "any") return kAll;
        for (unsigned k = 0; k < 5; ++k)
            if (n == names[k]) return 1u << k;
        fail("unknown type " + n);
    }
    void binder(Formula& f) {
        f.var = ident();
        if (!word("in")) fail("expected in");
        f.dom.types = type_set();
        if (word("within")) {
            f.dom.within = true;
            want("[");
            f.dom.d1 = cexpr();
            want(",");
            f.dom.d2 = cexpr();
            want("]");
            if (word("of")) {
                if (sym("(")) {
                    f.dom.centre_is_point = true;
                    f.dom.px = cexpr();
                    want(",");
                    f.dom.py = cexpr();
                    want(")");
                } else {
                    f.dom.centre = ident();
                }
            }
        }
        if (word("except")) f.dom.except = ident();
        want(":");
    }

    // formulas
    std::unique_ptr<Formula> formula() {
        auto left = conj();
        while (word("or")) left = bin(Formula::Or, std::move(left), conj());
        return left;
    }
    std::unique_ptr<Formula> conj() {
        auto left = until();
        while (word("and")) left = bin(Formula::And, std::move(left), until());
        return left;
    }
    std::unique_ptr<Formula> until() {
        auto left = prefix();
        while (is_word("U")) {
            ++pos_;
            auto f = std::make_unique<Formula>();
            f->kind = Formula::Until;
            interval(*f);
            f->f1 = std::move(left);
            f->f2 = prefix();
            left = std::move(f);
        }
        return left;
    }
    static std::unique_ptr<Formula> bin(Formula::Kind k, std::unique_ptr<Formula> a, std::unique_ptr<Formula> b) {
        auto f = std::make_unique<Formula>();
        f->kind = k;
        f->f1 = std::move(a);
        f->f2 = std::move(b);
        return f;
    }
    std::unique_ptr<Formula> prefix() {
        auto f = std::make_unique<Formula>();
        if (word("not")) {
            f->kind = Formula::Not;
            f->f1 = prefix();
            return f;
        }
        if (is_word("F") || is_word("G")) {
            f->kind = is_word("F") ? Formula::Ev : Formula::Alw;
            ++pos_;
            interval(*f);
            f->f1 = prefix();
            return f;
        }
        for (const char* q : {"forall", "exists", "count_sum", "count_avg", "atleast"}) {
            if (word(q)) {
                f->kind = Formula::Count;
                f->op = q;
                if (f->op != "forall" && f->op != "exists") {
                    want("(");
                    f->param = cexpr();
                    want(")");
                }
                binder(*f);
                f->f1 = formula();
                return f;
            }
        }
        for (const char* a : {"min", "max", "sum", "avg"}) {
            if (is_word(a) && peek(1).kind == Tok::Ident) {
                ++pos_;
                f->kind = Formula::Agg;
                f->op = a;
                binder(*f);
                f->e1 = arith();
                if (sym(">=")) f->ge = true;
                else if (sym("<=")) f->ge = false;
                else fail("expected >= or <=");
                f->e2 = arith();
                return f;
            }
        }
        return atom();
    }
    // A predicate `arith cmp arith`, or a parenthesised formula, true, false.
    std::unique_ptr<Formula> atom() {
        const std::size_t save = pos_;
        try {
            auto e = arith();
            if (is_sym(">=") || is_sym("<=")) {
                auto f = std::make_unique<Formula>();
                f->kind = sym(">=") ? Formula::Ge : (++pos_, Formula::Le);
                f->e1 = std::move(e);
                f->e2 = arith();
                return f;
            }
        } catch (const std::runtime_error&) {
        }
        pos_ = save;
        if (word("true")) {
            auto f = std::make_unique<Formula>();
            f->kind = Formula::True;
            return f;
        }
        if (word("false")) {
            auto f = std::make_unique<Formula>();
            f->kind = Formula::False;
            return f;
        }
        want("(");
        auto f = formula();
        want(")");
        return f;
    }

    // arithmetic
    static std::unique_ptr<Expr> node(Expr::Kind k, std::unique_ptr<Expr> a = nullptr, std::unique_ptr<Expr> b = nullptr) {
        auto e = std::make_unique<Expr>();
        e->kind = k;
        e->a = std::move(a);
        e->b = std::move(b);
        return e;
    }
    std::unique_ptr<Expr> arith() {
        auto e = term();
        for (;;) {
            if (sym("+")) e = node(Expr::Add, std::move(e), term());
            else if (sym("-")) e = node(Expr::Sub, std::move(e), term());
            else return e;
        }
    }
    std::unique_ptr<Expr> term() {
        auto e = unary();
        for (;;) {
            if (sym("*")) {
                e = node(Expr::Mul, std::move(e), unary());
            } else if (sym("/")) {
                auto d = unary();
                if (e->kind != Expr::Num || d->kind != Expr::Num) fail("division of non-constants");
                e->value /= d->value;
            } else {
                return e;
            }
        }
    }
    std::unique_ptr<Expr> unary() {
        if (sym("-")) return node(Expr::Neg, unary());
        return primary();
    }
    std::unique_ptr<Expr> primary() {
        if (peek().kind == Tok::Number) {
            auto e = node(Expr::Num);
            e->value = toks_[pos_++].number;
            return e;
        }
        if (word("inf")) {
            auto e = node(Expr::Num);
            e->value = std::numeric_limits<double>::infinity();
            return e;
        }
        if (sym("(")) {
            auto e = arith();
            want(")");
            return e;
        }
        if (sym("|")) {
            auto e = node(Expr::Abs, arith());
            want("|");
            return e;
        }
        const std::string n = ident();
        if (sym("(")) {
            if (n == "dist") {
                auto e = node(Expr::Dist);
                e->var = ident();
                want(",");
                e->var2 = ident();
                want(")");
                return e;
            }
            auto a = arith();
            if (n == "abs") {
                want(")");
                return node(Expr::Abs, std::move(a));
            }
            want(",");
            auto b = arith();
            want(")");
            if (n == "norm") return node(Expr::Norm, std::move(a), std::move(b));
            if (n == "min") return node(Expr::Min, std::move(a), std::move(b));
            if (n == "max") return node(Expr::Max, std::move(a), std::move(b));
            fail("unknown function " + n);
        }
        if (sym(".")) {
            auto e = node(Expr::Attr);
            e->var = n;
            e->attr = ident();
            return e;
        }
        const auto it = consts_.find(n);
        if (it == consts_.end()) fail("unknown name " + n);
        auto e = node(Expr::Num);
        e->value = it->second;
        return e;
    }

    std::vector<Tok> toks_;
    std::size_t pos_ = 0;
    double period_;
    std::map<std::string, double> consts_;
};

}  // namespace

Spec parse(const std::string& text, double period_s) {
    Parser p(text, period_s);
    return p.spec();
}

}  // namespace fleet::monitor::ref
