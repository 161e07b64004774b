// Error messages are one line (README "Bad input"), but they quote what the user wrote: JSON
// keys and names may hold newlines or other control characters, and binary files hold anything.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace semshade::io {

/// The text with control characters (newlines, tabs, NUL, DEL, ...) written as \n, \t, \xNN.
inline std::string oneLine(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (const char ch : text) {
        const unsigned char c = static_cast<unsigned char>(ch);
        if (c == '\n')
            out += "\\n";
        else if (c == '\r')
            out += "\\r";
        else if (c == '\t')
            out += "\\t";
        else if (c < 0x20 || c == 0x7f) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02x", c);
            out += buf;
        } else
            out += ch;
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
