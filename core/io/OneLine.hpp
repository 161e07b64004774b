// Error messages are one line (README "Bad input"), but they quote what the user wrote: JSON
// keys and names may hold newlines or other control characters, and binary files hold anything.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace semshade::io {

/// Length of the valid UTF-8 sequence starting at text[i] (1-4), or 0 when the bytes there are
/// not one (a stray continuation byte, a truncated or overlong sequence, a surrogate).
inline size_t utf8SequenceLength(const std::string& text, size_t i) {
    const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char c = byte(i);
    if (c < 0x80) return 1;
    size_t n = 0;
    unsigned int min = 0;
    if ((c & 0xe0) == 0xc0)
        n = 2, min = 0x80;
    else if ((c & 0xf0) == 0xe0)
        n = 3, min = 0x800;
    else if ((c & 0xf8) == 0xf0)
        n = 4, min = 0x10000;
    else
        return 0;
    if (i + n > text.size()) return 0;
    unsigned int code = c & (0x7f >> n);
    for (size_t k = 1; k < n; ++k) {
        if ((byte(i + k) & 0xc0) != 0x80) return 0;
        code = (code << 6) | (byte(i + k) & 0x3f);
    }
    if (code < min || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff)) return 0;
    return n;
}

/// The text with control characters (newlines, tabs, NUL, ESC, DEL, ...) written as \n, \t,
/// \xNN, and so are bytes that are not UTF-8 (binary files): a message can neither break the
/// line, nor drive the terminal, nor upset a reader that expects UTF-8. "Å" stays "Å".
inline std::string oneLine(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    const auto hex = [&out](unsigned char c) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\x%02x", c);
        out += buf;
    };
    for (size_t i = 0; i < text.size();) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        if (c == '\n')
            out += "\\n";
        else if (c == '\r')
            out += "\\r";
        else if (c == '\t')
            out += "\\t";
        else if (c < 0x20 || c == 0x7f)
            hex(c);
        else if (const size_t n = utf8SequenceLength(text, i); n > 1) {
            out.append(text, i, n);
            i += n;
            continue;
        } else if (n == 0)
            hex(c);
        else
            out += char(c);
        ++i;
    }
    return out;
}

/// Runs `load`, rethrowing its std::invalid_argument as one line.
template <typename F> auto oneLineErrors(F&& load) -> decltype(load()) {
    try {
        return load();
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(oneLine(e.what()));
    }
}

} // namespace semshade::io
