#pragma once
// Loader of the spec language (GRAMMAR.md) into the compiled form (compiled_spec.hpp).
// Single pass, recursive descent, no allocation: the compiled form is emitted in post-order
// while parsing, so it also runs on the target (a spec embedded in flash, parsed at boot).
// Every error carries the line and column of the offending token; the first error stops the
// load and leaves `out` empty. Cost: O(length of the text + nodes).
#include <cstddef>
#include <cstdint>

#include "monitor/compiled_spec.hpp"

namespace fleet::monitor {

enum class LoadStatus : std::uint8_t {
    Ok,
    Syntax,        ///< unexpected token, missing bracket, malformed number
    Name,          ///< unknown or duplicate name, unknown type or attribute
    Type,          ///< formula where an expression is needed or vice versa
    Range,         ///< bad interval, period, parameter
    Capacity,      ///< beyond a limit of limits.hpp
};

struct LoadError {
    LoadStatus status = LoadStatus::Ok;
    std::uint32_t line = 0;  // 32-bit: a long spec never wraps its positions
    std::uint32_t col = 0;
    char message[112] = {};

    /// "<source>:<line>:<col>: <message>" into out (always terminated). Returns out.
    const char* format(const char* source, char* out, std::size_t out_len) const;
};

/// Parses `text` (len bytes) with sample period period_s into `out`.
LoadStatus load_spec(const char* text, std::size_t len, float period_s, CompiledSpec& out, LoadError& err);

}  // namespace fleet::monitor
