#pragma once
// Text from files osclab did not write (a scene's names, a sidecar's lines, a model file's keys)
// shown on a terminal: every control character escaped, so that a message stays one line and no
// escape sequence reaches the terminal (a raw CR would overwrite the line, ESC [ … would move the
// cursor or recolour it).

#include <cstdio>
#include <string>
#include <string_view>

namespace osclab::io {

/// Whether `text` holds a C0 control character (a line break, a NUL, ESC; a tab unless
/// `tab_allowed`) or DEL: what no file name or shell line osclab writes holds.
inline bool hasControlCharacter(std::string_view text, bool tab_allowed = false) {
    for (const char ch : text) {
        const auto c = static_cast<unsigned char>(ch);
        if ((c < 0x20 && !(tab_allowed && c == '\t')) || c == 0x7f) return true;
    }
    return false;
}

/// `text` with every control character escaped: \n, \r, \t as written, the other C0 controls,
/// DEL and the C1 controls (U+0080..U+009F, which some terminals take as ESC-sequences) as
/// \xHH (\u00HH for C1). Other bytes, UTF-8 included, pass unchanged.
inline std::string printable(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size(); ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        char hex[8];
        if (c == '\n') {
            out += "\\n";
        } else if (c == '\r') {
            out += "\\r";
        } else if (c == '\t') {
            out += "\\t";
        } else if (c < 0x20 || c == 0x7f) {
            std::snprintf(hex, sizeof hex, "\\x%02x", c);
            out += hex;
        } else if (c == 0xc2 && i + 1 < text.size() &&
                   static_cast<unsigned char>(text[i + 1]) >= 0x80 &&
                   static_cast<unsigned char>(text[i + 1]) <= 0x9f) {
            std::snprintf(hex, sizeof hex, "\\u00%02x", static_cast<unsigned char>(text[++i]));
            out += hex;
        } else {
            out += static_cast<char>(c);
        }
    }
    return out;
}

}  // namespace osclab::io
