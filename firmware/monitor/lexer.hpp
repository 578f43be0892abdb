#pragma once
// Tokens of the spec language (GRAMMAR.md) with 1-based line and column. Keywords are
// identifiers; the parser tells them apart. `#` starts a comment to the end of the line.
// No allocation: tokens point into the source text.
#include <cstddef>
#include <cstdint>

namespace fleet::monitor {

enum class Tok : std::uint8_t {
    End,
    Ident,
    Number,
    LBracket,
    RBracket,
    LParen,
    RParen,
    Comma,
    Colon,
    Semicolon,
    Dot,
    Bar,
    Bang,
    Plus,
    Minus,
    Star,
    Slash,
    Ge,
    Le,
    Assign,
    Invalid,  ///< a character outside the language, or a malformed number
};

struct Token {
    Tok kind = Tok::End;
    const char* text = nullptr;
    std::uint16_t len = 0;
    std::uint32_t line = 1;
    std::uint32_t col = 1;
    float number = 0.0f;  ///< Tok::Number

    bool is(const char* word) const;  ///< Ident spelled exactly `word`
};

class Lexer {
public:
    Lexer(const char* text, std::size_t len) : p_(text), end_(text + len) {}
    Token next();

private:
    void skip_space_and_comments();
    Token number(Token t);

    const char* p_;
    const char* end_;
    std::uint32_t line_ = 1;
    std::uint32_t col_ = 1;
};

/// Decimal literal "ddd[.ddd][e[+-]dd]" to float: exact mantissa and power of ten combined in
/// one rounding when the mantissa has <= 7 digits and |exponent| <= 10 (every literal in the
/// specs); otherwise within a few ulps. False for a malformed literal.
bool parse_decimal(const char* s, std::size_t len, float& out);

}  // namespace fleet::monitor
