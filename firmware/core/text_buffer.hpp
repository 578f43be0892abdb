#pragma once
// Fixed-size, always NUL-terminated text builder for diagnostics (no snprintf: newlib's
// formatted output can pull in malloc). Appends beyond the capacity are dropped.
#include <cstddef>
#include <cstdint>

namespace fleet::core {

class TextBuffer {
public:
    TextBuffer(char* buf, std::size_t cap) : buf_(buf), cap_(cap) {
        if (cap_ > 0) buf_[0] = '\0';
    }
    TextBuffer& add(const char* s) {
        while (s != nullptr && *s != '\0') put(*s++);
        return *this;
    }
    TextBuffer& add(const char* s, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) put(s[i]);
        return *this;
    }
    TextBuffer& add(std::uint32_t v) {
        char digits[10];
        std::uint8_t n = 0;
        do {
            digits[n++] = static_cast<char>('0' + v % 10u);
            v /= 10u;
        } while (v != 0 && n < 10);
        while (n > 0) put(digits[--n]);
        return *this;
    }
    std::size_t size() const { return len_; }

private:
    void put(char c) {
        if (len_ + 1 < cap_) {
            buf_[len_++] = c;
            buf_[len_] = '\0';
        }
    }
    char* buf_;
    std::size_t cap_;
    std::size_t len_ = 0;
};

}  // namespace fleet::core
