// Reading user files with limits (InputFile.hpp): regular-file and size checks, gzip inflation
// with an output cap, the JSON nesting pre-scan and message quoting.
#include "io/InputFile.hpp"

#include "io/OneLine.hpp"

#include <fstream>
#include <stdexcept>
#include <system_error>
#include <vector>
#include <zlib.h>

namespace semshade::io {
namespace fs = std::filesystem;

namespace {

const char* kindOf(fs::file_type t) {
    switch (t) {
    case fs::file_type::directory:
        return "a directory";
    case fs::file_type::fifo:
        return "a FIFO";
    case fs::file_type::socket:
        return "a socket";
    case fs::file_type::block:
        return "a block device";
    case fs::file_type::character:
        return "a character device";
    default:
        return "not a regular file";
    }
}

// The JSON pointer of the value that opens nesting level `limit + 1`, found by walking the
// text again with a stack of (array index | object key) frames. Only called on refusal.
std::string pathAtDepth(const std::string& text, size_t limit) {
    struct Frame {
        bool array;
        size_t index;
        std::string key;
    };
    std::vector<Frame> stack;
    std::string lastString;
    const auto pointer = [&] {
        std::string p;
        for (const Frame& f : stack)
            p += "/" + (f.array ? std::to_string(f.index) : quoteForMessage(f.key, 40));
        return p.empty() ? std::string("/") : p;
    };
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '"') {
            std::string s;
            for (++i; i < text.size() && text[i] != '"'; ++i) {
                if (text[i] == '\\' && i + 1 < text.size()) ++i;
                s += text[i];
            }
            lastString = s;
        } else if (c == ':') {
            if (!stack.empty() && !stack.back().array) stack.back().key = lastString;
        } else if (c == ',') {
            if (!stack.empty() && stack.back().array) ++stack.back().index;
        } else if (c == '[' || c == '{') {
            if (stack.size() >= limit) return pointer();
            stack.push_back({c == '[', 0, {}});
        } else if ((c == ']' || c == '}') && !stack.empty()) {
            stack.pop_back();
        }
    }
    return pointer();
}

} // namespace

uint64_t checkInputFile(const fs::path& path, const std::string& what, uint64_t maxBytes) {
    const std::string label = what + " " + quoteForMessage(path.string(), 200);
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (ec) {
        if (ec == std::errc::too_many_symbolic_link_levels)
            throw std::invalid_argument(label + ": a symbolic link loop");
        if (ec == std::errc::no_such_file_or_directory || ec == std::errc::not_a_directory)
            throw std::invalid_argument(label + ": no such file");
        throw std::invalid_argument(label + ": cannot read (" + ec.message() + ")");
    }
    if (st.type() == fs::file_type::not_found) throw std::invalid_argument(label + ": no such file");
    if (st.type() != fs::file_type::regular)
        throw std::invalid_argument(label + ": is " + kindOf(st.type()) + ", not a regular file");
    const uint64_t size = fs::file_size(path, ec);
    if (ec) throw std::invalid_argument(label + ": cannot read (" + ec.message() + ")");
    if (size > maxBytes)
        throw std::invalid_argument(label + ": " + std::to_string(size) + " bytes, more than the limit of " +
                                    std::to_string(maxBytes) + " bytes");
    return size;
}

std::string readInputFile(const fs::path& path, const std::string& what, uint64_t maxBytes) {
    const uint64_t size = checkInputFile(path, what, maxBytes);
    const std::string label = what + " " + quoteForMessage(path.string(), 200);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::invalid_argument(label + ": cannot open for reading");
    std::string text(size_t(size), '\0');
    in.read(text.data(), std::streamsize(size));
    if (in.gcount() != std::streamsize(size)) throw std::invalid_argument(label + ": read failed");
    return text;
}

std::string readMaybeGzippedInputFile(const fs::path& path, const std::string& what, uint64_t maxBytes,
                                      uint64_t maxInflated) {
    std::string data = readInputFile(path, what, maxBytes);
    if (data.size() < 2 || uint8_t(data[0]) != 0x1f || uint8_t(data[1]) != 0x8b) return data;
    const std::string label = what + " " + quoteForMessage(path.string(), 200);
    z_stream z{};
    if (inflateInit2(&z, 15 + 32) != Z_OK) throw std::invalid_argument(label + ": cannot start zlib");
    std::string out;
    char buffer[1 << 16];
    z.next_in = reinterpret_cast<Bytef*>(data.data());
    z.avail_in = uInt(data.size());
    int rc = Z_OK;
    while (rc != Z_STREAM_END) {
        z.next_out = reinterpret_cast<Bytef*>(buffer);
        z.avail_out = sizeof buffer;
        rc = inflate(&z, Z_NO_FLUSH);
        if (rc != Z_OK && rc != Z_STREAM_END) {
            const std::string why = rc == Z_BUF_ERROR ? "truncated" : (z.msg ? z.msg : "corrupt");
            const uint64_t at = z.total_in;
            inflateEnd(&z);
            throw std::invalid_argument(label + ": gzip data " + why + " at byte " + std::to_string(at));
        }
        out.append(buffer, sizeof buffer - z.avail_out);
        if (out.size() > maxInflated) {
            inflateEnd(&z);
            throw std::invalid_argument(label + ": inflates to more than the limit of " +
                                        std::to_string(maxInflated) + " bytes");
        }
        // Concatenated members (gzip allows them): go on with the next one.
        if (rc == Z_STREAM_END && z.avail_in > 0) {
            inflateReset(&z);
            rc = Z_OK;
        }
    }
    inflateEnd(&z);
    return out;
}

void checkJsonDepth(const std::string& text, const std::string& source) {
    size_t depth = 0;
    bool inString = false;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (inString) {
            if (c == '\\')
                ++i;
            else if (c == '"')
                inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > size_t(kMaxJsonDepth)) {
                // The pointer to the 64th level can be kilobytes long: its start says where the
                // nesting begins, its end which key repeats, the middle nothing.
                std::string where = pathAtDepth(text, size_t(kMaxJsonDepth));
                if (where.size() > 120)
                    where = where.substr(0, 70) + "/.../" + where.substr(where.size() - 40);
                throw std::invalid_argument(source + ": " + oneLine(where) + ": nested deeper than " +
                                            std::to_string(kMaxJsonDepth) + " levels");
            }
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
}

std::string quoteForMessage(const std::string& text, size_t limit) {
    const std::string escaped = oneLine(text);
    if (escaped.size() <= limit) return escaped;
    // Cut at a character boundary: never inside a UTF-8 sequence or an escape.
    size_t cut = limit;
    while (cut > 0 && (static_cast<unsigned char>(escaped[cut]) & 0xC0) == 0x80)
        --cut;
    const size_t slash = escaped.rfind('\\', cut);
    if (slash != std::string::npos && cut - slash < 4) cut = slash;
    return escaped.substr(0, cut) + "...";
}

} // namespace semshade::io
