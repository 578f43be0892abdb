#include "monitor/lexer.hpp"

namespace fleet::monitor {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }

float pow10f(int e) {
    float r = 1.0f;
    float base = 10.0f;
    unsigned n = static_cast<unsigned>(e < 0 ? -e : e);
    while (n != 0) {  // exact for |e| <= 10 (10^10 = 2^10 * 5^10, 5^10 < 2^24)
        if (n & 1u) r *= base;
        base *= base;
        n >>= 1u;
    }
    return r;
}

}  // namespace

bool Token::is(const char* word) const {
    if (kind != Tok::Ident) return false;
    std::uint16_t i = 0;
    for (; i < len; ++i)
        if (word[i] != text[i]) return false;
    return word[i] == '\0';
}

bool parse_decimal(const char* s, std::size_t len, float& out) {
    std::size_t i = 0;
    std::uint32_t mantissa = 0;
    int exp10 = 0;
    bool any = false;
    for (; i < len && is_digit(s[i]); ++i, any = true) {
        if (mantissa < 100000000u) {
            mantissa = mantissa * 10u + static_cast<std::uint32_t>(s[i] - '0');
        } else {
            ++exp10;  // drop digits beyond 9 significant ones
        }
    }
    if (i < len && s[i] == '.') {
        ++i;
        for (; i < len && is_digit(s[i]); ++i, any = true) {
            if (mantissa < 100000000u) {
                mantissa = mantissa * 10u + static_cast<std::uint32_t>(s[i] - '0');
                --exp10;
                }
        }
    }
    if (!any) return false;
    if (i < len && (s[i] == 'e' || s[i] == 'E')) {
        ++i;
        bool neg = false;
        if (i < len && (s[i] == '+' || s[i] == '-')) neg = s[i++] == '-';
        if (i >= len || !is_digit(s[i])) return false;
        int e = 0;
        for (; i < len && is_digit(s[i]); ++i)
            if (e < 1000) e = e * 10 + (s[i] - '0');
        exp10 += neg ? -e : e;
    }
    if (i != len) return false;
    if (mantissa == 0) {
        out = 0.0f;
        return true;
    }
    if (exp10 > 38 + 9) return false;
    const float m = static_cast<float>(mantissa);
    float v = m;
    if (exp10 >= 0) {
        while (exp10 > 10) {
            v *= 1e10f;
            exp10 -= 10;
        }
        v *= pow10f(exp10);
    } else {
        while (exp10 < -10) {
            v /= 1e10f;
            exp10 += 10;
        }
        v /= pow10f(exp10);  // dividing by an exact power of ten rounds once
    }
    out = v;
    return v - v == 0.0f;  // reject overflow to inf
}

void Lexer::skip_space_and_comments() {
    while (p_ < end_) {
        const char c = *p_;
        if (c == '\n') {
            ++line_;
            col_ = 1;
            ++p_;
        } else if (c == ' ' || c == '\t' || c == '\r') {
            ++col_;
            ++p_;
        } else if (c == '#') {
            while (p_ < end_ && *p_ != '\n') ++p_;
        } else {
            return;
        }
    }
}

Token Lexer::number(Token t) {
    const char* start = p_;
    while (p_ < end_ && (is_digit(*p_) || *p_ == '.')) ++p_;
    if (p_ < end_ && (*p_ == 'e' || *p_ == 'E')) {
        const char* q = p_ + 1;
        if (q < end_ && (*q == '+' || *q == '-')) ++q;
        if (q < end_ && is_digit(*q)) {
            p_ = q;
            while (p_ < end_ && is_digit(*p_)) ++p_;
        }
    }
    // A letter glued to a number ("3x") is malformed, not two tokens.
    while (p_ < end_ && (is_alpha(*p_) || is_digit(*p_))) ++p_;
    t.len = static_cast<std::uint16_t>(p_ - start);
    col_ += t.len;
    t.kind = parse_decimal(start, t.len, t.number) ? Tok::Number : Tok::Invalid;
    return t;
}

Token Lexer::next() {
    skip_space_and_comments();
    Token t;
    t.text = p_;
    t.line = line_;
    t.col = col_;
    if (p_ >= end_) {
        t.kind = Tok::End;
        return t;
    }
    const char c = *p_;
    if (is_digit(c) || (c == '.' && p_ + 1 < end_ && is_digit(p_[1]))) return number(t);
    if (is_alpha(c)) {
        const char* start = p_;
        while (p_ < end_ && (is_alpha(*p_) || is_digit(*p_))) ++p_;
        t.kind = Tok::Ident;
        t.len = static_cast<std::uint16_t>(p_ - start);
        col_ += t.len;
        return t;
    }
    t.len = 1;
    ++p_;
    ++col_;
    switch (c) {
        case '[': t.kind = Tok::LBracket; break;
        case ']': t.kind = Tok::RBracket; break;
        case '(': t.kind = Tok::LParen; break;
        case ')': t.kind = Tok::RParen; break;
        case ',': t.kind = Tok::Comma; break;
        case ':': t.kind = Tok::Colon; break;
        case ';': t.kind = Tok::Semicolon; break;
        case '.': t.kind = Tok::Dot; break;
        case '|': t.kind = Tok::Bar; break;
        case '!': t.kind = Tok::Bang; break;
        case '+': t.kind = Tok::Plus; break;
        case '-': t.kind = Tok::Minus; break;
        case '*': t.kind = Tok::Star; break;
        case '/': t.kind = Tok::Slash; break;
        case '=': t.kind = Tok::Assign; break;
        case '>':
        case '<':
            if (p_ < end_ && *p_ == '=') {
                ++p_;
                ++col_;
                t.len = 2;
                t.kind = c == '>' ? Tok::Ge : Tok::Le;
            } else {
                t.kind = Tok::Invalid;  // strict comparisons are not in the language
            }
            break;
        default: t.kind = Tok::Invalid; break;
    }
    return t;
}

}  // namespace fleet::monitor
