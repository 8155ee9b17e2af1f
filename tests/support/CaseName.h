#pragma once
// Readable names for the cases of table-driven (parameterized) tests.
#include <cctype>
#include <string>

namespace osclab::testing {

/// A readable GoogleTest case name from a line of input: letters and digits kept, every other
/// run of characters one '_' ("goto .4 .2 nan" → "goto_4_2_nan").
inline std::string caseName(const std::string& text) {
    std::string out;
    for (const char c : text) {
        if (std::isalnum(static_cast<unsigned char>(c))) {
            out += c;
        } else if (!out.empty() && out.back() != '_') {
            out += '_';
        }
    }
    while (!out.empty() && out.back() == '_') out.pop_back();
    return out.empty() ? "empty" : out;
}

}  // namespace osclab::testing
