#include "security/key_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace fleet::sim {

namespace {

constexpr int kKeyDigits = static_cast<int>(2u * core::kSipHashKeyBytes);

int hex_value(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string describe(char c) {
    const auto byte = static_cast<unsigned char>(c);
    char buf[32];
    if (byte >= 0x20u && byte < 0x7Fu) std::snprintf(buf, sizeof buf, "'%c'", c);
    else std::snprintf(buf, sizeof buf, "byte 0x%02X", static_cast<unsigned>(byte));
    return buf;
}

std::string where(const std::string& source, int line) { return source + ":" + std::to_string(line) + ": "; }

}  // namespace

bool parse_secoc_key(const std::string& text, const std::string& source, core::SecOcKey& out,
                     std::string& error) noexcept {
    error.clear();
    core::SecOcKey key{};
    int digits = 0;
    int line = 1;
    int column = 1;
    int last_digit_line = 0;  // where the key's digits ended, for a short key
    int overflow_line = 0;    // where the first digit past 32 was
    bool comment = false;
    bool line_has_content = false;  // something other than blanks before this column
    for (char c : text) {
        if (c == '\n') {
            ++line;
            column = 1;
            comment = false;
            line_has_content = false;
            continue;
        }
        const int this_column = column++;
        if (comment || is_blank(c)) continue;
        if (c == '#' && !line_has_content) {
            comment = true;
            continue;
        }
        line_has_content = true;
        const int v = hex_value(c);
        if (v < 0) {
            error = where(source, line) + "non-hex character " + describe(c) + " at column " +
                    std::to_string(this_column) + " (expected 32 hex digits)";
            return false;
        }
        if (digits < kKeyDigits) {
            auto& b = key.bytes[digits / 2];
            b = static_cast<std::uint8_t>(digits % 2 == 0 ? v << 4 : b | v);
            last_digit_line = line;
        } else if (overflow_line == 0) {
            overflow_line = line;
        }
        ++digits;
    }
    if (digits != kKeyDigits) {
        const int at = digits > kKeyDigits ? overflow_line : (last_digit_line > 0 ? last_digit_line : line);
        error = where(source, at) + "wrong key length: " + std::to_string(digits) +
                " hex digits, expected 32 (a 128-bit key)";
        return false;
    }
    out = key;
    return true;
}

bool load_secoc_key(const std::string& path, core::SecOcKey& out, std::string& error) noexcept {
    error.clear();
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
        error = path + ": cannot open key file: " + std::strerror(errno);
        return false;
    }
    std::string text;
    char buf[512];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
    const bool read_failed = std::ferror(f) != 0;
    std::fclose(f);
    if (read_failed) {
        error = path + ": cannot read key file";
        return false;
    }
    return parse_secoc_key(text, path, out, error);
}

}  // namespace fleet::sim
