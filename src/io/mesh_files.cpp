#include "io/mesh_files.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>

#include "common/input_file.h"
#include "common/position_weld.h"

namespace proxycook {

namespace {

// Vertex indices are uint32_t: a file may hold at most this many vertices.
constexpr uint64_t kMaxVertexCount = 0xffffffffull;

Error invalid(const std::string& file, std::string where, std::string what, std::string code = "parse") {
    return makeError(ErrorKind::InvalidInput, file, std::move(where), std::move(what), std::move(code));
}

Error unsupported(const std::string& file, std::string where, std::string what) {
    return makeError(ErrorKind::Unsupported, file, std::move(where), std::move(what), "unsupported");
}

std::string lineWhere(uint64_t line) { return "line " + std::to_string(line); }

// A token quoted for a message: at most 40 characters, control bytes escaped, so a hostile file cannot forge lines.
std::string quoted(std::string_view token) {
    std::string out = "'";
    for (size_t i = 0; i < token.size() && i < 40; ++i) {
        const auto c = static_cast<unsigned char>(token[i]);
        if (c < 0x20 || c >= 0x7f) {
            static const char* hex = "0123456789abcdef";
            out += "\\x";
            out += hex[c >> 4];
            out += hex[c & 15];
        } else {
            out += static_cast<char>(c);
        }
    }
    if (token.size() > 40) out += "...";
    return out + "'";
}

// ---------------------------------------------------------------------------------------------------------------
// Numbers

enum class NumberStatus { Ok, Garbage, OutOfRange, NotFinite };

// A decimal real as the whole token (an optional '+' allowed), to the nearest double. Underflow gives the nearest
// double (0 or subnormal); overflow (1e999) is OutOfRange; nan/inf are NotFinite.
NumberStatus parseReal(std::string_view token, double& out) {
    const char* first = token.data();
    const char* last = first + token.size();
    if (first != last && *first == '+') ++first;
    if (first == last || *first == '+') return NumberStatus::Garbage;
    const auto [ptr, ec] = std::from_chars(first, last, out);
    if (ec == std::errc::invalid_argument || ptr != last) return NumberStatus::Garbage;
    if (ec == std::errc::result_out_of_range) {
        // from_chars reports underflow like overflow; strtod tells them apart (the token is short text here).
        const std::string copy(first, last);
        const double value = std::strtod(copy.c_str(), nullptr);
        if (!std::isfinite(value)) return NumberStatus::OutOfRange;
        out = value;
    }
    return std::isfinite(out) ? NumberStatus::Ok : NumberStatus::NotFinite;
}

// A decimal integer as the whole token (an optional '+' allowed). False when it is not one or overflows int64.
bool parseInteger(std::string_view token, int64_t& out) {
    const char* first = token.data();
    const char* last = first + token.size();
    if (first != last && *first == '+') ++first;
    if (first == last || *first == '+') return false;
    const auto [ptr, ec] = std::from_chars(first, last, out);
    return ec == std::errc() && ptr == last;
}

std::string numberProblem(NumberStatus status, std::string_view token) {
    switch (status) {
        case NumberStatus::NotFinite:
            return quoted(token) + " is not a finite number";
        case NumberStatus::OutOfRange:
            return quoted(token) + " is out of the range of a double";
        default:
            return quoted(token) + " is not a number";
    }
}

std::string numberCode(NumberStatus status) { return status == NumberStatus::NotFinite ? "non-finite" : "parse"; }

// A count declared by a header: a non-negative integer.
std::optional<std::string> parseCount(std::string_view token, uint64_t& out) {
    int64_t value = 0;
    if (!parseInteger(token, value)) {
        if (!token.empty() && token[0] == '-') return "count " + quoted(token) + " is negative";
        // Digits only but beyond int64: a count no file can hold.
        if (!token.empty() && std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; }))
            return "count " + quoted(token) + " is too large";
        return "count " + quoted(token) + " is not an integer";
    }
    if (value < 0) return "count " + quoted(token) + " is negative";
    out = static_cast<uint64_t>(value);
    return std::nullopt;
}

// ---------------------------------------------------------------------------------------------------------------
// Text

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Lines of a text, '\n' or "\r\n" terminated, numbered from 1.
struct LineReader {
    std::string_view text;
    size_t pos = 0;
    uint64_t line = 0;  // number of the line last returned

    bool next(std::string_view& out) {
        if (pos >= text.size()) return false;
        const void* found = std::memchr(text.data() + pos, '\n', text.size() - pos);
        const size_t end = found ? static_cast<size_t>(static_cast<const char*>(found) - text.data()) : text.size();
        out = text.substr(pos, end - pos);
        pos = found ? end + 1 : text.size();
        ++line;
        if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
        return true;
    }
};

// Whitespace-separated tokens of one line.
struct Tokens {
    std::string_view text;
    size_t pos = 0;

    bool next(std::string_view& out) {
        while (pos < text.size() && isSpace(text[pos]))
            ++pos;
        if (pos >= text.size()) return false;
        const size_t start = pos;
        while (pos < text.size() && !isSpace(text[pos]))
            ++pos;
        out = text.substr(start, pos - start);
        return true;
    }
};

// Faces with fewer than 3 vertices: skipped, counted, and reported once with the first one's place.
struct SkippedFaces {
    size_t count = 0;
    std::string first_where;

    void add(std::string where) {
        if (count++ == 0) first_where = std::move(where);
    }
    void report(PlainMesh& mesh) const {
        if (count == 0) return;
        mesh.warnings.push_back({"faces-skipped", mesh.file + ": skipped " + std::to_string(count) +
                                                      " faces with fewer than 3 vertices (the first at " + first_where +
                                                      ")"});
    }
};

void fan(const std::vector<uint32_t>& face, std::vector<uint32_t>& triangles) {
    for (size_t k = 1; k + 1 < face.size(); ++k)
        triangles.insert(triangles.end(), {face[0], face[k], face[k + 1]});
}

// ---------------------------------------------------------------------------------------------------------------
// OBJ

Result<PlainMesh> parseObj(std::string_view bytes, const std::string& file) {
    PlainMesh mesh;
    mesh.file = file;
    LineReader lines{bytes};
    SkippedFaces skipped;
    std::string joined;  // a line continued with '\' and the lines that continue it
    std::vector<uint32_t> face;
    uint64_t max_index = 0, max_index_line = 0;  // the largest positive index and where it first appears
    std::string_view line;
    while (lines.next(line)) {
        const uint64_t line_no = lines.line;
        if (!line.empty() && line.back() == '\\') {
            joined.assign(line.substr(0, line.size() - 1));
            std::string_view more;
            while (lines.next(more)) {
                joined += ' ';
                if (!more.empty() && more.back() == '\\') {
                    joined.append(more.substr(0, more.size() - 1));
                    continue;
                }
                joined.append(more);
                break;
            }
            line = joined;
        }
        Tokens tokens{line};
        std::string_view keyword;
        if (!tokens.next(keyword)) continue;
        if (keyword == "v") {
            const uint64_t number = mesh.vertices.size() + 1;
            if (number > kMaxVertexCount)
                return invalid(file, lineWhere(line_no), "more than 2^32 - 1 vertices", "count");
            double values[3] = {0, 0, 0};
            int count = 0;
            std::string_view token;
            while (tokens.next(token)) {
                if (token[0] == '#') break;  // a trailing comment
                double value = 0;
                const NumberStatus status = parseReal(token, value);
                if (status != NumberStatus::Ok)
                    return invalid(file, lineWhere(line_no),
                                   "vertex " + std::to_string(number) + ": " + numberProblem(status, token),
                                   numberCode(status));
                if (count < 3) values[count] = value;
                ++count;
            }
            if (count < 3 || count > 7)
                return invalid(file, lineWhere(line_no),
                               "vertex " + std::to_string(number) + " has " + std::to_string(count) +
                                   " numbers; expected x y z, optionally followed by w or a colour");
            mesh.vertices.push_back({values[0], values[1], values[2]});
        } else if (keyword == "f") {
            face.clear();
            std::string_view token;
            while (tokens.next(token)) {
                if (token[0] == '#') break;
                const std::string_view head = token.substr(0, token.find('/'));
                int64_t index = 0;
                if (!parseInteger(head, index))
                    return invalid(file, lineWhere(line_no), "face corner " + quoted(token) + " is not a vertex index",
                                   "bad-index");
                if (index == 0)
                    return invalid(file, lineWhere(line_no), "face index 0 (OBJ indices start at 1)", "bad-index");
                if (index < 0) {
                    // Relative: -1 is the last vertex defined before this line.
                    const uint64_t back = index == INT64_MIN ? uint64_t(1) << 63 : static_cast<uint64_t>(-index);
                    if (back > mesh.vertices.size())
                        return invalid(file, lineWhere(line_no),
                                       "relative face index " + std::to_string(index) +
                                           " reaches before the first vertex (" + std::to_string(mesh.vertices.size()) +
                                           " vertices defined before it)",
                                       "bad-index");
                    face.push_back(static_cast<uint32_t>(mesh.vertices.size() - back));
                } else {
                    const auto positive = static_cast<uint64_t>(index);
                    if (positive > kMaxVertexCount)
                        return invalid(file, lineWhere(line_no),
                                       "face index " + std::to_string(index) + " is beyond any vertex count",
                                       "bad-index");
                    if (positive > max_index) {
                        max_index = positive;
                        max_index_line = line_no;
                    }
                    face.push_back(static_cast<uint32_t>(positive - 1));
                }
            }
            if (face.size() < 3) {
                skipped.add(lineWhere(line_no));
                continue;
            }
            fan(face, mesh.triangles);
        }
        // Everything else (comments, vt, vn, vp, g, o, s, usemtl, mtllib, l, p, curves) carries no surface geometry.
        // mtllib in particular is never opened: a plain-mesh read touches no other file.
    }
    if (max_index > mesh.vertices.size())
        return invalid(file, lineWhere(max_index_line),
                       "face index " + std::to_string(max_index) + " refers past the last vertex (the file has " +
                           std::to_string(mesh.vertices.size()) + " vertices)",
                       "bad-index");
    skipped.report(mesh);
    return mesh;
}

// ---------------------------------------------------------------------------------------------------------------
// OFF

// The next line with content, '#' comments removed; false at the end of the text.
bool nextContentLine(LineReader& lines, std::string_view& line) {
    while (lines.next(line)) {
        const size_t hash = line.find('#');
        if (hash != std::string_view::npos) line = line.substr(0, hash);
        if (std::any_of(line.begin(), line.end(), [](char c) { return !isSpace(c); })) return true;
    }
    return false;
}

// Binary OFF, after the PLY section (it shares the binary loads).
Result<PlainMesh> parseBinaryOff(std::string_view data, int extra, const std::string& file);

Result<PlainMesh> parseOff(std::string_view bytes, const std::string& file) {
    PlainMesh mesh;
    mesh.file = file;
    LineReader lines{bytes};
    std::string_view line;
    if (!nextContentLine(lines, line)) return invalid(file, "", "the file is empty", "truncated");
    Tokens tokens{line};
    std::string_view token;
    tokens.next(token);
    const uint64_t header_line = lines.line;
    std::vector<std::string_view> counts;
    if (token.size() >= 3 && token.substr(token.size() - 3) == "OFF") {
        std::string_view prefix = token.substr(0, token.size() - 3);
        // Per-vertex values after x y z in binary OFF: texture coordinates 2, colour 4 (RGBA), normal 3.
        int extra = 0;
        if (prefix.starts_with("ST")) {
            prefix.remove_prefix(2);
            extra += 2;
        }
        if (prefix.starts_with("C")) {
            prefix.remove_prefix(1);
            extra += 4;
        }
        if (prefix.starts_with("N")) {
            prefix.remove_prefix(1);
            extra += 3;
        }
        if (prefix.starts_with("4") || prefix.starts_with("n"))
            return unsupported(file, lineWhere(header_line),
                               "OFF variant " + quoted(token) + " (4D or n-dimensional vertices) is not supported");
        if (!prefix.empty())
            return invalid(file, lineWhere(header_line), "unknown OFF header keyword " + quoted(token));
        if (tokens.next(token)) {
            if (token == "BINARY") return parseBinaryOff(bytes.substr(lines.pos), extra, file);
            counts.push_back(token);
        }
    } else {
        counts.push_back(token);  // no keyword: the header is the counts line (the keyword is optional)
    }
    while (tokens.next(token))
        counts.push_back(token);
    uint64_t counts_line = header_line;
    if (counts.empty()) {
        if (!nextContentLine(lines, line))
            return invalid(file, "", "the file ends before the vertex and face counts", "truncated");
        counts_line = lines.line;
        Tokens count_tokens{line};
        while (count_tokens.next(token))
            counts.push_back(token);
    }
    if (counts.size() < 2 || counts.size() > 3)
        return invalid(file, lineWhere(counts_line),
                       "expected 'vertices faces edges' counts, found " + std::to_string(counts.size()) + " values");
    uint64_t vertex_count = 0, face_count = 0, edge_count = 0;
    for (size_t k = 0; k < counts.size(); ++k) {
        uint64_t& target = k == 0 ? vertex_count : (k == 1 ? face_count : edge_count);
        if (auto problem = parseCount(counts[k], target))
            return invalid(file, lineWhere(counts_line), *problem, "count");
    }
    // A vertex line takes at least 6 bytes ("0 0 0\n"), a face line at least 8 ("3 0 1 2\n").
    const uint64_t remaining = bytes.size() - std::min(bytes.size(), lines.pos);
    if (vertex_count > kMaxVertexCount || vertex_count > remaining / 6 || face_count > remaining / 8 ||
        6 * vertex_count + 8 * face_count > remaining + 1)
        return invalid(file, lineWhere(counts_line),
                       "declares " + std::to_string(vertex_count) + " vertices and " + std::to_string(face_count) +
                           " faces, more than the remaining " + std::to_string(remaining) + " bytes can hold",
                       "count");
    mesh.vertices.reserve(vertex_count);
    mesh.triangles.reserve(3 * face_count);
    for (uint64_t i = 0; i < vertex_count; ++i) {
        if (!nextContentLine(lines, line))
            return invalid(
                file, "vertex " + std::to_string(i),
                "the file ends after " + std::to_string(i) + " of " + std::to_string(vertex_count) + " vertices",
                "truncated");
        Tokens values{line};
        double xyz[3];
        for (double& value : xyz) {
            if (!values.next(token))
                return invalid(file, lineWhere(lines.line) + " vertex " + std::to_string(i),
                               "a vertex needs 3 coordinates");
            const NumberStatus status = parseReal(token, value);
            if (status != NumberStatus::Ok)
                return invalid(file, lineWhere(lines.line) + " vertex " + std::to_string(i),
                               numberProblem(status, token), numberCode(status));
        }
        mesh.vertices.push_back({xyz[0], xyz[1], xyz[2]});  // further values (colour, normal) are not geometry
    }
    SkippedFaces skipped;
    std::vector<uint32_t> face;
    for (uint64_t f = 0; f < face_count; ++f) {
        if (!nextContentLine(lines, line))
            return invalid(file, "face " + std::to_string(f),
                           "the file ends after " + std::to_string(f) + " of " + std::to_string(face_count) + " faces",
                           "truncated");
        const std::string where = lineWhere(lines.line) + " face " + std::to_string(f);
        Tokens values{line};
        values.next(token);
        uint64_t size = 0;
        if (auto problem = parseCount(token, size)) return invalid(file, where, "vertex " + *problem, "count");
        face.clear();
        for (uint64_t k = 0; k < size; ++k) {
            // The line holds the indices: a declared size beyond them is caught here, before any allocation.
            if (!values.next(token))
                return invalid(file, where,
                               "declares " + std::to_string(size) + " vertices but its line lists " + std::to_string(k),
                               "count");
            int64_t index = 0;
            if (!parseInteger(token, index))
                return invalid(file, where, quoted(token) + " is not a vertex index", "bad-index");
            if (index < 0 || static_cast<uint64_t>(index) >= vertex_count)
                return invalid(file, where,
                               "vertex index " + std::to_string(index) + " is out of range (the file has " +
                                   std::to_string(vertex_count) + " vertices, numbered from 0)",
                               "bad-index");
            face.push_back(static_cast<uint32_t>(index));
        }
        if (face.size() < 3) {
            skipped.add(where);
            continue;
        }
        fan(face, mesh.triangles);  // values after the indices are the face's colour
    }
    skipped.report(mesh);
    return mesh;
}

// ---------------------------------------------------------------------------------------------------------------
// PLY

enum class PlyType { Int8, Uint8, Int16, Uint16, Int32, Uint32, Float32, Float64 };

std::optional<PlyType> plyType(std::string_view name) {
    static const std::pair<const char*, PlyType> kNames[] = {
        {"char", PlyType::Int8},      {"int8", PlyType::Int8},       {"uchar", PlyType::Uint8},
        {"uint8", PlyType::Uint8},    {"short", PlyType::Int16},     {"int16", PlyType::Int16},
        {"ushort", PlyType::Uint16},  {"uint16", PlyType::Uint16},   {"int", PlyType::Int32},
        {"int32", PlyType::Int32},    {"uint", PlyType::Uint32},     {"uint32", PlyType::Uint32},
        {"float", PlyType::Float32},  {"float32", PlyType::Float32}, {"double", PlyType::Float64},
        {"float64", PlyType::Float64}};
    for (const auto& [n, type] : kNames)
        if (name == n) return type;
    return std::nullopt;
}

size_t plySize(PlyType type) {
    switch (type) {
        case PlyType::Int8:
        case PlyType::Uint8:
            return 1;
        case PlyType::Int16:
        case PlyType::Uint16:
            return 2;
        case PlyType::Int32:
        case PlyType::Uint32:
        case PlyType::Float32:
            return 4;
        case PlyType::Float64:
            return 8;
    }
    return 0;
}

bool plyIsInteger(PlyType type) { return type != PlyType::Float32 && type != PlyType::Float64; }

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::Float32;  // the item type for a list
    bool list = false;
    PlyType count_type = PlyType::Uint8;
};

struct PlyElement {
    std::string name;
    uint64_t count = 0;
    std::vector<PlyProperty> properties;
};

enum class PlyFormat { Ascii, BinaryLittle, BinaryBig };

// Binary values, read with bounds already checked by the caller.
template <typename T>
T loadBinary(const unsigned char* p, bool big_endian) {
    using Bits = std::conditional_t<
        sizeof(T) == 1, uint8_t,
        std::conditional_t<sizeof(T) == 2, uint16_t, std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>>;
    Bits bits;
    std::memcpy(&bits, p, sizeof bits);
    if (big_endian != (std::endian::native == std::endian::big)) {
        if constexpr (sizeof(T) == 2) bits = __builtin_bswap16(bits);
        if constexpr (sizeof(T) == 4) bits = __builtin_bswap32(bits);
        if constexpr (sizeof(T) == 8) bits = __builtin_bswap64(bits);
    }
    return std::bit_cast<T>(bits);
}

double binaryReal(PlyType type, const unsigned char* p, bool big) {
    switch (type) {
        case PlyType::Int8:
            return loadBinary<int8_t>(p, big);
        case PlyType::Uint8:
            return loadBinary<uint8_t>(p, big);
        case PlyType::Int16:
            return loadBinary<int16_t>(p, big);
        case PlyType::Uint16:
            return loadBinary<uint16_t>(p, big);
        case PlyType::Int32:
            return loadBinary<int32_t>(p, big);
        case PlyType::Uint32:
            return loadBinary<uint32_t>(p, big);
        case PlyType::Float32:
            return loadBinary<float>(p, big);
        case PlyType::Float64:
            return loadBinary<double>(p, big);
    }
    return 0;
}

int64_t binaryInteger(PlyType type, const unsigned char* p, bool big) {
    switch (type) {
        case PlyType::Int8:
            return loadBinary<int8_t>(p, big);
        case PlyType::Uint8:
            return loadBinary<uint8_t>(p, big);
        case PlyType::Int16:
            return loadBinary<int16_t>(p, big);
        case PlyType::Uint16:
            return loadBinary<uint16_t>(p, big);
        case PlyType::Int32:
            return loadBinary<int32_t>(p, big);
        case PlyType::Uint32:
            return loadBinary<uint32_t>(p, big);
        default:
            return 0;  // the header check refuses non-integer counts and indices
    }
}

// The data section of a PLY file, one value at a time, in either encoding. Errors name the element instance.
class PlyData {
public:
    PlyData(std::string_view data, PlyFormat format, uint64_t first_line)
        : data_(data), format_(format), line_(first_line) {}

    bool ascii() const { return format_ == PlyFormat::Ascii; }
    uint64_t line() const { return line_; }
    size_t remaining() const { return data_.size() - pos_; }

    // The next value as a real. False at the end of the data (status Garbage) or on a bad number.
    bool real(PlyType type, double& out, NumberStatus& status, std::string_view& token) {
        if (ascii()) {
            if (!nextToken(token)) {
                status = NumberStatus::Garbage;
                return false;
            }
            status = parseReal(token, out);
            return status == NumberStatus::Ok;
        }
        const size_t size = plySize(type);
        token = {};
        if (remaining() < size) {
            status = NumberStatus::Garbage;
            return false;
        }
        out = binaryReal(type, bytes() + pos_, format_ == PlyFormat::BinaryBig);
        pos_ += size;
        status = std::isfinite(out) ? NumberStatus::Ok : NumberStatus::NotFinite;
        return status == NumberStatus::Ok;
    }

    // The next value as an integer (types are integers: the header check ensures it). False at the end or on text
    // that is not an integer; `token` holds the text (ascii) for the message.
    bool integer(PlyType type, int64_t& out, std::string_view& token) {
        if (ascii()) return nextToken(token) && parseInteger(token, out);
        const size_t size = plySize(type);
        token = {};
        if (remaining() < size) return false;
        out = binaryInteger(type, bytes() + pos_, format_ == PlyFormat::BinaryBig);
        pos_ += size;
        return true;
    }

    // Skips one value; false at the end of the data.
    bool skip(PlyType type) {
        if (ascii()) {
            std::string_view token;
            return nextToken(token);
        }
        if (remaining() < plySize(type)) return false;
        pos_ += plySize(type);
        return true;
    }

    // Skips `count` binary values at once (ascii: one by one); false when the data ends first.
    bool skipMany(PlyType type, uint64_t count) {
        if (!ascii()) {
            if (count > remaining() / plySize(type)) return false;
            pos_ += static_cast<size_t>(count * plySize(type));
            return true;
        }
        for (uint64_t k = 0; k < count; ++k)
            if (!skip(type)) return false;
        return true;
    }

private:
    const unsigned char* bytes() const { return reinterpret_cast<const unsigned char*>(data_.data()); }

    bool nextToken(std::string_view& token) {
        while (pos_ < data_.size() && (isSpace(data_[pos_]) || data_[pos_] == '\n')) {
            if (data_[pos_] == '\n') ++line_;
            ++pos_;
        }
        if (pos_ >= data_.size()) return false;
        const size_t start = pos_;
        while (pos_ < data_.size() && !isSpace(data_[pos_]) && data_[pos_] != '\n')
            ++pos_;
        token = data_.substr(start, pos_ - start);
        return true;
    }

    std::string_view data_;
    PlyFormat format_;
    size_t pos_ = 0;
    uint64_t line_;
};

Result<PlainMesh> parsePly(std::string_view bytes, const std::string& file) {
    PlainMesh mesh;
    mesh.file = file;
    LineReader lines{bytes};
    std::string_view line;
    if (!lines.next(line) || (line != "ply" && !(line.starts_with("ply") && isSpace(line[3]))))
        return invalid(file, "line 1", "not a PLY file (it does not start with 'ply')");
    std::optional<PlyFormat> format;
    std::vector<PlyElement> elements;
    bool ended = false;
    while (!ended && lines.next(line)) {
        const std::string where = "header " + lineWhere(lines.line);
        Tokens tokens{line};
        std::string_view keyword;
        if (!tokens.next(keyword)) continue;
        std::vector<std::string_view> args;
        std::string_view token;
        if (keyword == "comment" || keyword == "obj_info") continue;
        while (tokens.next(token))
            args.push_back(token);
        if (keyword == "format") {
            if (args.size() != 2) return invalid(file, where, "expected 'format TYPE 1.0'");
            if (args[1] != "1.0") return unsupported(file, where, "PLY version " + quoted(args[1]));
            if (args[0] == "ascii") {
                format = PlyFormat::Ascii;
            } else if (args[0] == "binary_little_endian") {
                format = PlyFormat::BinaryLittle;
            } else if (args[0] == "binary_big_endian") {
                format = PlyFormat::BinaryBig;
            } else {
                return unsupported(file, where, "PLY format " + quoted(args[0]));
            }
        } else if (keyword == "element") {
            if (args.size() != 2) return invalid(file, where, "expected 'element NAME COUNT'");
            PlyElement element;
            element.name = std::string(args[0]);
            if (auto problem = parseCount(args[1], element.count)) return invalid(file, where, *problem, "count");
            elements.push_back(std::move(element));
        } else if (keyword == "property") {
            if (elements.empty()) return invalid(file, where, "a property before any element");
            PlyProperty property;
            if (!args.empty() && args[0] == "list") {
                if (args.size() != 4) return invalid(file, where, "expected 'property list COUNT_TYPE TYPE NAME'");
                const auto count_type = plyType(args[1]);
                const auto item_type = plyType(args[2]);
                if (!count_type || !item_type)
                    return unsupported(file, where, "property type " + quoted(count_type ? args[2] : args[1]));
                if (!plyIsInteger(*count_type))
                    return invalid(file, where, "a list count of type " + quoted(args[1]) + " (not an integer)");
                property.list = true;
                property.count_type = *count_type;
                property.type = *item_type;
                property.name = std::string(args[3]);
            } else {
                if (args.size() != 2) return invalid(file, where, "expected 'property TYPE NAME'");
                const auto type = plyType(args[0]);
                if (!type) return unsupported(file, where, "property type " + quoted(args[0]));
                property.type = *type;
                property.name = std::string(args[1]);
            }
            elements.back().properties.push_back(std::move(property));
        } else if (keyword == "end_header") {
            ended = true;
        } else {
            return invalid(file, where, "unknown header keyword " + quoted(keyword));
        }
    }
    if (!ended) return invalid(file, "header", "the header has no end_header line", "truncated");
    if (!format) return invalid(file, "header", "the header has no format line");

    // Which element holds what.
    int vertex_element = -1, face_element = -1;
    int axis_property[3] = {-1, -1, -1};
    int index_property = -1;
    for (size_t e = 0; e < elements.size(); ++e) {
        const PlyElement& element = elements[e];
        if (element.name == "vertex" && vertex_element < 0) {
            vertex_element = static_cast<int>(e);
            for (size_t p = 0; p < element.properties.size(); ++p) {
                const PlyProperty& property = element.properties[p];
                for (int axis = 0; axis < 3; ++axis)
                    if (property.name == std::string(1, char('x' + axis)) && !property.list && axis_property[axis] < 0)
                        axis_property[axis] = static_cast<int>(p);
            }
        } else if (element.name == "face" && face_element < 0) {
            face_element = static_cast<int>(e);
            int lists = 0, last_list = -1;
            for (size_t p = 0; p < element.properties.size(); ++p) {
                const PlyProperty& property = element.properties[p];
                if (!property.list) continue;
                ++lists;
                last_list = static_cast<int>(p);
                if ((property.name == "vertex_indices" || property.name == "vertex_index") && index_property < 0)
                    index_property = static_cast<int>(p);
            }
            if (index_property < 0 && lists == 1) index_property = last_list;
            if (index_property < 0 && element.count > 0)
                return invalid(file, "header", "element 'face' has no list property 'vertex_indices'");
            if (index_property >= 0 && !plyIsInteger(element.properties[size_t(index_property)].type))
                return unsupported(file, "header", "face indices that are not integers");
        }
    }
    if (vertex_element < 0) return invalid(file, "header", "the file has no 'vertex' element");
    for (int axis = 0; axis < 3; ++axis)
        if (axis_property[axis] < 0)
            return invalid(file, "header",
                           std::string("element 'vertex' has no scalar property '") + char('x' + axis) + "'");
    const uint64_t vertex_count = elements[size_t(vertex_element)].count;
    if (vertex_count > kMaxVertexCount)
        return invalid(file, "header", "declares " + std::to_string(vertex_count) + " vertices (at most 2^32 - 1)",
                       "count");

    // Every count against the bytes after the header: a binary instance takes at least its scalars plus its list
    // counts, an ascii one at least 2 bytes per value. Nothing is allocated for a count before this check.
    const std::string_view data = bytes.substr(std::min(bytes.size(), lines.pos));
    uint64_t needed = 0;
    for (const PlyElement& element : elements) {
        uint64_t per_instance = 0;
        for (const PlyProperty& property : element.properties)
            per_instance +=
                *format == PlyFormat::Ascii ? 2 : plySize(property.list ? property.count_type : property.type);
        if (per_instance == 0) continue;
        if (element.count > (data.size() + 1) / per_instance || needed + element.count * per_instance > data.size() + 1)
            return invalid(file, "header",
                           "element '" + element.name + "' declares " + std::to_string(element.count) +
                               " entries, more than the " + std::to_string(data.size()) +
                               " bytes after the header can hold",
                           "count");
        needed += element.count * per_instance;
    }

    PlyData values(data, *format, lines.line + 1);
    // Reserved for float coordinates (12 bytes a vertex); narrower types grow the vector as they are read.
    mesh.vertices.reserve(std::min<uint64_t>(vertex_count, data.size() / 12 + 1));
    SkippedFaces skipped;
    std::vector<uint32_t> face;
    for (size_t e = 0; e < elements.size(); ++e) {
        const PlyElement& element = elements[e];
        if (element.properties.empty()) continue;  // no bytes, whatever its count
        const bool is_vertex = static_cast<int>(e) == vertex_element;
        const bool is_face = static_cast<int>(e) == face_element;
        if (is_face && index_property >= 0) {
            // A face that yields a triangle holds a count and 3 indices: reserve no more than the bytes allow.
            const PlyProperty& list = element.properties[size_t(index_property)];
            const uint64_t smallest =
                *format == PlyFormat::Ascii ? 8 : plySize(list.count_type) + 3 * plySize(list.type);
            mesh.triangles.reserve(3 * std::min<uint64_t>(element.count, data.size() / smallest + 1));
        }
        for (uint64_t i = 0; i < element.count; ++i) {
            auto where = [&] {
                const std::string instance = element.name + " " + std::to_string(i);
                return values.ascii() ? lineWhere(values.line()) + " " + instance : instance;
            };
            auto cut_short = [&] {
                return invalid(file, where(),
                               "the data ends inside element '" + element.name + "' (entry " + std::to_string(i) +
                                   " of " + std::to_string(element.count) + ")",
                               "truncated");
            };
            double xyz[3] = {0, 0, 0};
            face.clear();
            for (size_t p = 0; p < element.properties.size(); ++p) {
                const PlyProperty& property = element.properties[p];
                if (property.list) {
                    int64_t size = 0;
                    std::string_view token;
                    if (!values.integer(property.count_type, size, token)) {
                        if (values.ascii() && !token.empty())
                            return invalid(file, where(), "list size " + quoted(token) + " is not an integer", "count");
                        return cut_short();
                    }
                    // Bounded by the bytes left (an ascii value takes at least 2 bytes, a binary one its size).
                    const uint64_t per_item = values.ascii() ? 2 : plySize(property.type);
                    if (size < 0 || static_cast<uint64_t>(size) > (values.remaining() + 1) / per_item)
                        return invalid(file, where(),
                                       "list '" + property.name + "' declares " + std::to_string(size) +
                                           " items, more than the remaining " + std::to_string(values.remaining()) +
                                           " bytes can hold",
                                       "count");
                    if (!(is_face && static_cast<int>(p) == index_property)) {
                        if (!values.skipMany(property.type, static_cast<uint64_t>(size))) return cut_short();
                        continue;
                    }
                    for (int64_t k = 0; k < size; ++k) {
                        int64_t index = 0;
                        if (!values.integer(property.type, index, token)) {
                            if (values.ascii() && !token.empty())
                                return invalid(file, where(), quoted(token) + " is not a vertex index", "bad-index");
                            return cut_short();
                        }
                        if (index < 0 || static_cast<uint64_t>(index) >= vertex_count)
                            return invalid(file, where(),
                                           "vertex index " + std::to_string(index) + " is out of range (the file has " +
                                               std::to_string(vertex_count) + " vertices, numbered from 0)",
                                           "bad-index");
                        face.push_back(static_cast<uint32_t>(index));
                    }
                    continue;
                }
                int axis = -1;
                if (is_vertex)
                    for (int a = 0; a < 3; ++a)
                        if (axis_property[a] == static_cast<int>(p)) axis = a;
                if (axis < 0) {
                    if (!values.skip(property.type)) return cut_short();
                    continue;
                }
                NumberStatus status = NumberStatus::Ok;
                std::string_view token;
                if (!values.real(property.type, xyz[axis], status, token)) {
                    if (values.ascii() && token.empty()) return cut_short();
                    if (!values.ascii() && status == NumberStatus::Garbage) return cut_short();
                    const std::string problem =
                        values.ascii() ? numberProblem(status, token)
                                       : std::string("coordinate ") + char('x' + axis) + " is NaN or infinite";
                    return invalid(file, where(), problem, numberCode(status));
                }
            }
            if (is_vertex) mesh.vertices.push_back({xyz[0], xyz[1], xyz[2]});
            if (is_face && index_property >= 0) {
                if (face.size() < 3) {
                    skipped.add(where());
                } else {
                    fan(face, mesh.triangles);
                }
            }
        }
    }
    skipped.report(mesh);
    return mesh;
}

// Binary OFF (Geomview): after the "OFF BINARY" line, big-endian int32 counts V F E, V vertices of 3 + `extra`
// float32, then per face int32 n, n int32 indices, int32 k and k float32 colour values (0 <= k <= 4).
Result<PlainMesh> parseBinaryOff(std::string_view data, int extra, const std::string& file) {
    PlainMesh mesh;
    mesh.file = file;
    const auto* p = reinterpret_cast<const unsigned char*>(data.data());
    size_t pos = 0;
    auto left = [&] { return data.size() - pos; };
    auto int32 = [&](int32_t& out) {
        if (left() < 4) return false;
        out = loadBinary<int32_t>(p + pos, true);
        pos += 4;
        return true;
    };
    int32_t counts[3];
    for (int32_t& c : counts)
        if (!int32(c)) return invalid(file, "header", "the file ends inside the binary counts", "truncated");
    if (counts[0] < 0 || counts[1] < 0)
        return invalid(
            file, "header",
            "negative count (" + std::to_string(counts[0]) + " vertices, " + std::to_string(counts[1]) + " faces)",
            "count");
    const auto vertex_count = static_cast<uint64_t>(counts[0]), face_count = static_cast<uint64_t>(counts[1]);
    const uint64_t vertex_bytes = 4 * (3 + static_cast<uint64_t>(extra));
    // A face takes at least its two int32 counts.
    if (vertex_count > left() / vertex_bytes || face_count > left() / 8 ||
        vertex_count * vertex_bytes + face_count * 8 > left())
        return invalid(file, "header",
                       "declares " + std::to_string(vertex_count) + " vertices and " + std::to_string(face_count) +
                           " faces, more than the remaining " + std::to_string(left()) + " bytes can hold",
                       "count");
    mesh.vertices.reserve(vertex_count);
    for (uint64_t i = 0; i < vertex_count; ++i, pos += vertex_bytes) {
        const Vec3 v{loadBinary<float>(p + pos, true), loadBinary<float>(p + pos + 4, true),
                     loadBinary<float>(p + pos + 8, true)};
        if (!isFinite(v))
            return invalid(file, "vertex " + std::to_string(i), "a coordinate is NaN or infinite", "non-finite");
        mesh.vertices.push_back(v);
    }
    SkippedFaces skipped;
    std::vector<uint32_t> face;
    for (uint64_t f = 0; f < face_count; ++f) {
        const std::string where = "face " + std::to_string(f);
        int32_t size = 0, colours = 0;
        if (!int32(size)) return invalid(file, where, "the file ends inside the faces", "truncated");
        if (size < 0 || static_cast<uint64_t>(size) > left() / 4)
            return invalid(file, where,
                           "declares " + std::to_string(size) + " vertices, more than the remaining " +
                               std::to_string(left()) + " bytes can hold",
                           "count");
        face.clear();
        for (int32_t k = 0; k < size; ++k) {
            int32_t index = 0;
            int32(index);  // present: size <= left() / 4 was checked
            if (index < 0 || static_cast<uint64_t>(index) >= vertex_count)
                return invalid(file, where,
                               "vertex index " + std::to_string(index) + " is out of range (the file has " +
                                   std::to_string(vertex_count) + " vertices, numbered from 0)",
                               "bad-index");
            face.push_back(static_cast<uint32_t>(index));
        }
        if (!int32(colours)) return invalid(file, where, "the file ends inside the faces", "truncated");
        if (colours < 0 || colours > 4 || static_cast<uint64_t>(colours) * 4 > left())
            return invalid(file, where, "a colour of " + std::to_string(colours) + " values (0 to 4)", "count");
        pos += 4 * static_cast<size_t>(colours);
        if (face.size() < 3) {
            skipped.add(where);
            continue;
        }
        fan(face, mesh.triangles);
    }
    skipped.report(mesh);
    return mesh;
}

// ---------------------------------------------------------------------------------------------------------------
// STL

// A small direct-mapped memo of recent corners in front of the welder, keyed by the corner's raw float32 bits: an
// STL stores each vertex once per triangle using it, and a file written in mesh order repeats a corner within a few
// thousand triangles, so most corners are found here (in cache) without the welder's random table access. Equal
// bits are equal values, so a hit gives exactly the number the welder gave those bits; values that are equal with
// different bits (-0 and +0) miss here and are welded by the welder as before. Only finite corners are stored, so a
// hit needs no finiteness check. Results do not depend on it: the memo only skips lookups whose answer it knows.
class RecentCorners {
public:
    struct Bits {
        uint32_t x, y, z;
    };
    RecentCorners() : slots_(kSize) {}

    static Bits bitsAt(const unsigned char* p) {
        return {loadBinary<uint32_t>(p, false), loadBinary<uint32_t>(p + 4, false), loadBinary<uint32_t>(p + 8, false)};
    }
    // The welded number of `bits`, or -1 when they are not in the memo.
    int64_t find(const Bits& bits) const {
        const Slot& slot = slots_[slotOf(bits)];
        if (slot.index_plus_one != 0 && slot.bits.x == bits.x && slot.bits.y == bits.y && slot.bits.z == bits.z)
            return int64_t(slot.index_plus_one) - 1;
        return -1;
    }
    void remember(const Bits& bits, uint32_t index) { slots_[slotOf(bits)] = {bits, index + 1}; }

private:
    static constexpr int kBits = 14;  // 16384 slots of 16 bytes: 256 KiB, about the size of a core's L2 cache
    static constexpr size_t kSize = size_t(1) << kBits;
    struct Slot {
        Bits bits;
        uint32_t index_plus_one;  // 0: empty
    };
    static size_t slotOf(const Bits& bits) {
        const uint64_t h = (uint64_t(bits.x) * 0x9e3779b97f4a7c15ull) ^ (uint64_t(bits.y) * 0xc2b2ae3d27d4eb4full) ^
                           (uint64_t(bits.z) * 0x165667b19e3779f9ull);
        return static_cast<size_t>(h >> (64 - kBits));
    }
    std::vector<Slot> slots_;
};

Result<PlainMesh> parseBinaryStl(std::string_view bytes, uint64_t count, const std::string& file) {
    PlainMesh mesh;
    mesh.file = file;
    const auto* base = reinterpret_cast<const unsigned char*>(bytes.data()) + 84;
    auto cornerAt = [&](uint64_t t, int k) { return base + 50 * t + 12 + 12 * k; };
    auto corner = [&](uint64_t t, int k) {
        const unsigned char* p = cornerAt(t, k);
        return Vec3{loadBinary<float>(p, false), loadBinary<float>(p + 4, false), loadBinary<float>(p + 8, false)};
    };
    // A closed surface has about half as many vertices as triangles.
    PositionWelder welder(static_cast<size_t>(count / 2 + 4));
    RecentCorners recent;
    mesh.triangles.reserve(static_cast<size_t>(3 * count));  // appended, not zero-filled first
    adviseHugePages(mesh.triangles.data(), mesh.triangles.capacity() * sizeof(uint32_t));
    // Each corner is looked up in the memo kAhead triangles early. A hit is final (welded numbers never change, so
    // what the memo said then is still true when the corner is reached); for a miss the welder's table slot is
    // fetched then, and its hash kept for the add. At the corner itself a miss is looked up again (the corner may
    // have first appeared in between), then added to the welder.
    constexpr uint64_t kAhead = 8;
    struct Ahead {
        int64_t known[3];  // the welded number, or -1
        uint64_t hash[3];  // hashOf the corner when known is -1
    };
    Ahead ahead[kAhead];
    auto lookAhead = [&](uint64_t t) {
        Ahead& slot = ahead[t % kAhead];
        for (int k = 0; k < 3; ++k) {
            slot.known[k] = recent.find(RecentCorners::bitsAt(cornerAt(t, k)));
            if (slot.known[k] >= 0) continue;
            slot.hash[k] = PositionWelder::hashOf(corner(t, k));
            welder.prefetch(slot.hash[k]);
        }
    };
    for (uint64_t u = 0; u < std::min(kAhead, count); ++u)
        lookAhead(u);
    for (uint64_t t = 0; t < count; ++t) {
        const Ahead& slot = ahead[t % kAhead];
        uint32_t numbers[3];
        for (int k = 0; k < 3; ++k) {
            if (slot.known[k] >= 0) {
                numbers[k] = static_cast<uint32_t>(slot.known[k]);
                continue;
            }
            const RecentCorners::Bits bits = RecentCorners::bitsAt(cornerAt(t, k));
            const int64_t known = recent.find(bits);
            if (known >= 0) {
                numbers[k] = static_cast<uint32_t>(known);
                continue;
            }
            const Vec3 p = corner(t, k);
            if (!isFinite(p))
                return invalid(file, "triangle " + std::to_string(t),
                               "corner " + std::to_string(k) + " has a coordinate that is NaN or infinite",
                               "non-finite");
            numbers[k] = welder.add(p, slot.hash[k]);
            recent.remember(bits, numbers[k]);
        }
        mesh.triangles.insert(mesh.triangles.end(), numbers, numbers + 3);
        if (t + kAhead < count) lookAhead(t + kAhead);
    }
    mesh.vertices = welder.takePositions();
    mesh.vertices_distinct = true;
    return mesh;
}

Result<PlainMesh> parseAsciiStl(std::string_view bytes, const std::string& file) {
    PlainMesh mesh;
    mesh.file = file;
    PositionWelder welder;
    LineReader lines{bytes};
    std::string_view line;
    bool in_solid = false, in_facet = false;
    uint32_t corners[3] = {0, 0, 0};
    int corner_count = 0;
    uint64_t facet = 0;
    while (lines.next(line)) {
        Tokens tokens{line};
        std::string_view keyword;
        if (!tokens.next(keyword)) continue;
        const std::string where = lineWhere(lines.line);
        if (keyword == "solid") {
            if (in_solid) return invalid(file, where, "'solid' inside another solid");
            in_solid = true;
        } else if (keyword == "endsolid") {
            if (!in_solid || in_facet) return invalid(file, where, "'endsolid' without an open solid");
            in_solid = false;
        } else if (keyword == "facet") {
            if (!in_solid || in_facet) return invalid(file, where, "'facet' outside a solid or inside a facet");
            in_facet = true;
            corner_count = 0;  // the normal is not read: it is recomputed from the corners wherever needed
        } else if (keyword == "outer" || keyword == "endloop") {
            if (!in_facet) return invalid(file, where, quoted(keyword) + " outside a facet");
        } else if (keyword == "vertex") {
            if (!in_facet) return invalid(file, where, "'vertex' outside a facet");
            if (corner_count == 3)
                return invalid(file, where, "facet " + std::to_string(facet) + " has more than 3 vertices");
            double xyz[3];
            std::string_view token;
            for (double& value : xyz) {
                if (!tokens.next(token)) return invalid(file, where, "a vertex needs 3 coordinates");
                const NumberStatus status = parseReal(token, value);
                if (status != NumberStatus::Ok)
                    return invalid(file, where, "facet " + std::to_string(facet) + ": " + numberProblem(status, token),
                                   numberCode(status));
            }
            if (welder.size() >= kMaxVertexCount) return invalid(file, where, "more than 2^32 - 1 vertices", "count");
            corners[corner_count++] = welder.add({xyz[0], xyz[1], xyz[2]});
        } else if (keyword == "endfacet") {
            if (!in_facet) return invalid(file, where, "'endfacet' without a facet");
            if (corner_count != 3)
                return invalid(file, where,
                               "facet " + std::to_string(facet) + " has " + std::to_string(corner_count) +
                                   " vertices; an STL facet has 3");
            mesh.triangles.insert(mesh.triangles.end(), {corners[0], corners[1], corners[2]});
            in_facet = false;
            ++facet;
        } else {
            return invalid(file, where, "unknown STL keyword " + quoted(keyword));
        }
    }
    // A missing final endsolid is common and harmless; a facet cut short is not.
    if (in_facet) return invalid(file, lineWhere(lines.line), "the file ends inside a facet", "truncated");
    mesh.vertices = welder.takePositions();
    mesh.vertices_distinct = true;
    return mesh;
}

Result<PlainMesh> parseStl(std::string_view bytes, const std::string& file) {
    // A byte order mark before an ascii "solid" (a binary header may start with anything: it is left alone).
    if (bytes.starts_with("\xEF\xBB\xBF") && bytes.substr(3, 5) == "solid") bytes.remove_prefix(3);
    size_t start = 0;
    while (start < bytes.size() && (isSpace(bytes[start]) || bytes[start] == '\n'))
        ++start;
    const bool says_solid = bytes.substr(start, 5) == "solid";
    if (bytes.size() >= 84) {
        const uint64_t count = loadBinary<uint32_t>(reinterpret_cast<const unsigned char*>(bytes.data()) + 80, false);
        // A binary file's size is fixed by its count. Binary headers may begin with "solid" too: the size decides.
        if (84 + 50 * count == bytes.size()) return parseBinaryStl(bytes, count, file);
        if (!says_solid)
            return invalid(file, "header",
                           "binary STL declares " + std::to_string(count) + " triangles, which take " +
                               std::to_string(84 + 50 * count) + " bytes, but the file has " +
                               std::to_string(bytes.size()),
                           "count");
    }
    if (!says_solid)
        return invalid(file, "header",
                       "neither a binary STL (shorter than its 84-byte header) nor an ascii one (no 'solid')",
                       "truncated");
    return parseAsciiStl(bytes, file);
}

// ---------------------------------------------------------------------------------------------------------------

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

Result<PlainMesh> loadGltfMesh(const std::string& path, const LoadOptions& options) {
    auto scene = loadScene(path, options);
    if (!scene) return scene.error();
    PlainMesh mesh;
    mesh.file = path;
    mesh.warnings = scene->warnings;
    const std::vector<Mat4> world = computeWorldTransforms(*scene);
    for (size_t n = 0; n < scene->nodes.size(); ++n) {
        const SceneNode& node = scene->nodes[n];
        if (node.mesh < 0) continue;
        // glTF: a skinned mesh's node transform is ignored; its positions are already in model space.
        const Mat4 transform = node.skin >= 0 ? Mat4{} : world[n];
        for (const ScenePrimitive& primitive : scene->meshes[static_cast<size_t>(node.mesh)].primitives) {
            const auto base = static_cast<uint32_t>(mesh.vertices.size());
            for (const Vec3& p : primitive.positions)
                mesh.vertices.push_back(transformPoint(transform, p));
            for (uint32_t index : primitive.indices)
                mesh.triangles.push_back(base + index);
        }
    }
    if (mesh.vertices.empty()) {
        return makeError(ErrorKind::Processing, path, "", "no node places a triangle mesh", "no-mesh");
    }
    return mesh;
}

}  // namespace

Result<PlainMesh> parsePlainMesh(std::string_view bytes, PlainMeshFormat format, const std::string& file) {
    // A UTF-8 byte order mark before text would hide the first statement (an OBJ's first vertex, shifting every
    // index after it). STL decides for itself (a binary header may begin with those bytes).
    if (format != PlainMeshFormat::Stl && bytes.starts_with("\xEF\xBB\xBF")) bytes.remove_prefix(3);
    switch (format) {
        case PlainMeshFormat::Obj:
            return parseObj(bytes, file);
        case PlainMeshFormat::Off:
            return parseOff(bytes, file);
        case PlainMeshFormat::Ply:
            return parsePly(bytes, file);
        case PlainMeshFormat::Stl:
            return parseStl(bytes, file);
    }
    return unsupported(file, "", "unknown plain mesh format");
}

Result<PlainMesh> loadPlainMesh(const std::string& path, const LoadOptions& options) {
    const std::string ext = lowerExtension(path);
    if (ext == ".gltf" || ext == ".glb") return loadGltfMesh(path, options);
    std::optional<PlainMeshFormat> format;
    if (ext == ".obj") format = PlainMeshFormat::Obj;
    if (ext == ".off") format = PlainMeshFormat::Off;
    if (ext == ".ply") format = PlainMeshFormat::Ply;
    if (ext == ".stl" || ext == ".stla" || ext == ".stlb") format = PlainMeshFormat::Stl;
    if (!format) {
        return makeError(ErrorKind::Unsupported, path, "",
                         "unknown mesh format '" + ext + "' (expected .gltf, .glb, .obj, .ply, .off or .stl)");
    }
    // Mapped when large: a big STL or PLY is parsed straight from the page cache, neither copied nor zero-filled.
    auto bytes = mapInputFile(path, {}, path);
    if (!bytes) return bytes.error();
    return parsePlainMesh(bytes->view(), *format, path);
}

}  // namespace proxycook
