#pragma once
// A mission's SecOC key (firmware/core/secoc.hpp) from a text file: 32 hex digits, the
// key's bytes 0..15 in order, two digits a byte, either case. Whitespace may split the
// digits anywhere (also across lines); lines whose first non-blank character is '#' are
// comments. Example:
//     # mission 2024-06-01, fleet A
//     00112233 44556677
//     8899aabb ccddeeff
#include <string>

#include "core/secoc.hpp"

namespace fleet::sim {

/// Reads and parses a key file. On failure returns false, leaves out unchanged and sets
/// error to "<path>:<line>: <reason>" (no line when the file cannot be opened). Never throws.
bool load_secoc_key(const std::string& path, core::SecOcKey& out, std::string& error) noexcept;

/// The same on text already in memory; source_name stands in for the path in errors.
bool parse_secoc_key(const std::string& text, const std::string& source_name, core::SecOcKey& out,
                     std::string& error) noexcept;

}  // namespace fleet::sim
