// The glTF container module (see gltf_container.h).
#include "io/gltf_container.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>

namespace proxycook::gltf_container {

namespace fs = std::filesystem;

namespace {

uint32_t readU32(std::string_view bytes, size_t offset) {
    uint32_t v = 0;
    for (int i = 3; i >= 0; --i)
        v = (v << 8) | static_cast<uint8_t>(bytes[offset + static_cast<size_t>(i)]);
    return v;
}

void appendU32(std::string& out, uint32_t v) {
    for (int i = 0; i < 4; ++i)
        out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

int base64Value(char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+' || c == '-') return 62;
    if (c == '/' || c == '_') return 63;
    return -1;
}

int hexValue(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

bool hasGlbExtension(const std::string& file) {
    std::string ext = fs::path(file).extension().string();
    for (char& c : ext)
        c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".glb";
}

std::string printable(std::string_view bytes) {
    std::string out;
    for (char c : bytes)
        out += (c >= 0x20 && c < 0x7f) ? c : '?';
    return out;
}

// A URI for a message: data: URIs hold whole buffers, so only their first characters are shown; control
// characters are escaped so a URI cannot forge lines of output.
std::string shortUri(std::string_view uri) {
    const size_t keep = isDataUri(uri) ? 40 : 300;
    std::string out;
    for (size_t i = 0; i < uri.size() && i < keep; ++i) {
        const auto c = static_cast<unsigned char>(uri[i]);
        if (c < 0x20 || c == 0x7f) {
            static constexpr char kHex[] = "0123456789abcdef";
            out += "\\x";
            out += kHex[c >> 4];
            out += kHex[c & 15];
        } else {
            out += static_cast<char>(c);
        }
    }
    if (uri.size() > keep) out += "... (" + std::to_string(uri.size()) + " characters)";
    return out;
}

// Closes the descriptor on every return path.
struct FileDescriptor {
    int fd = -1;
    ~FileDescriptor() {
        if (fd >= 0) ::close(fd);
    }
};

}  // namespace

Result<GlbParts> splitGlb(std::string_view bytes, const std::string& file) {
    GlbParts out;
    if (bytes.empty()) return makeError(ErrorKind::InvalidInput, file, "", "the file is empty (0 bytes)", "empty");
    auto fail = [&](const std::string& what) {
        return makeError(ErrorKind::InvalidInput, file, "GLB", what, "bad-glb");
    };
    if (bytes.size() < 4 || readU32(bytes, 0) != kGlbMagic) {
        // A .glb must be binary: parsing its bytes as JSON would only produce a misleading syntax error.
        if (hasGlbExtension(file)) {
            std::string seen;
            for (size_t i = 0; i < std::min<size_t>(bytes.size(), 4); ++i) {
                static constexpr char kHex[] = "0123456789abcdef";
                const auto c = static_cast<unsigned char>(bytes[i]);
                seen += std::string(seen.empty() ? "" : " ") + kHex[c >> 4] + kHex[c & 15];
            }
            return fail("the magic is " + seen + " ('" + printable(bytes.substr(0, 4)) +
                        "'), expected 67 6c 54 46 ('glTF')");
        }
        out.json = bytes;
        return out;
    }
    out.glb = true;
    if (bytes.size() < 20)
        return fail("truncated: " + std::to_string(bytes.size()) +
                    " bytes, the header and the JSON chunk header need 20");
    const uint32_t version = readU32(bytes, 4);
    if (version != 2)
        return makeError(ErrorKind::Unsupported, file, "GLB",
                         "container version " + std::to_string(version) + " (only glTF 2.0 GLB, version 2)", "bad-glb");
    const uint64_t length = readU32(bytes, 8);
    if (length > bytes.size())
        return fail("truncated: the header says " + std::to_string(length) + " bytes, the file has " +
                    std::to_string(bytes.size()));
    if (length < 20) return fail("the header's length " + std::to_string(length) + " is below the minimum 20");
    const uint64_t json_length = readU32(bytes, 12);
    if (readU32(bytes, 16) != kChunkJson) return fail("the first chunk is not of type JSON");
    if (20 + json_length > length)
        return fail("truncated: the JSON chunk of " + std::to_string(json_length) + " bytes runs past the end (" +
                    std::to_string(length) + " bytes)");
    // Every chunk after JSON (BIN first, then any others) must fit whole; nothing may follow the last one.
    uint64_t at = 20 + json_length;
    for (int chunk = 1; at < length; ++chunk) {
        const uint64_t left = length - at;
        if (left < 8)
            return fail(std::to_string(left) + " stray bytes after the last chunk (at byte " + std::to_string(at) +
                        "), too few for a chunk header of 8");
        const uint64_t chunk_length = readU32(bytes, size_t(at));
        if (chunk_length > left - 8)
            return fail("truncated: the chunk after JSON declares " + std::to_string(chunk_length) + " bytes, only " +
                        std::to_string(left - 8) + " follow" +
                        (chunk > 1 ? " (chunk " + std::to_string(chunk) + ")" : std::string()));
        at += 8 + chunk_length;
    }
    out.json = bytes.substr(20, size_t(json_length));
    out.rest = bytes.substr(size_t(20 + json_length), size_t(length - 20 - json_length));
    if (out.rest.size() >= 8 && readU32(out.rest, 4) == kChunkBin) out.bin = out.rest.substr(8, readU32(out.rest, 0));
    return out;
}

Result<GltfContainer> splitGltfContainer(std::string_view bytes, const std::string& file) {
    auto parts = splitGlb(bytes, file);
    if (!parts) return parts.error();
    GltfContainer out;
    out.glb = parts->glb;
    out.json = std::string(parts->json);
    if (parts->bin) out.bin = std::string(*parts->bin);
    return out;
}

std::string joinGlbChunks(std::string_view json, std::string_view chunks) {
    std::string json_chunk(json);
    while (json_chunk.size() % 4 != 0)
        json_chunk.push_back(' ');
    const size_t total = 12 + 8 + json_chunk.size() + chunks.size();
    std::string out;
    out.reserve(total);
    appendU32(out, kGlbMagic);
    appendU32(out, 2);
    appendU32(out, static_cast<uint32_t>(total));
    appendU32(out, static_cast<uint32_t>(json_chunk.size()));
    appendU32(out, kChunkJson);
    out += json_chunk;
    out += chunks;
    return out;
}

std::string joinGlb(std::string_view json, const std::optional<std::string>& bin) {
    if (!bin) return joinGlbChunks(json, {});
    std::string bin_chunk;
    bin_chunk.reserve(8 + bin->size() + 3);
    const size_t padded = (bin->size() + 3) / 4 * 4;
    appendU32(bin_chunk, static_cast<uint32_t>(padded));
    appendU32(bin_chunk, kChunkBin);
    bin_chunk += *bin;
    bin_chunk.resize(8 + padded, '\0');
    return joinGlbChunks(json, bin_chunk);
}

bool base64DecodedSize(std::string_view text, uint64_t& size, size_t* bad_at) {
    uint64_t symbols = 0;
    for (size_t i = 0; i < text.size(); ++i) {
        if (text[i] == '=') break;
        if (base64Value(text[i]) < 0) {
            if (bad_at) *bad_at = i;
            return false;
        }
        ++symbols;
    }
    size = symbols * 6 / 8;
    return true;
}

bool decodeBase64(std::string_view text, std::string& out, size_t* bad_at) {
    uint64_t size = 0;
    if (!base64DecodedSize(text, size, bad_at)) return false;
    out.clear();
    out.reserve(size_t(size));
    uint32_t accumulator = 0;
    int bits = 0;
    for (char c : text) {
        if (c == '=') break;
        accumulator = (accumulator << 6) | static_cast<uint32_t>(base64Value(c));
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<char>((accumulator >> bits) & 0xFF));
        }
    }
    return true;
}

bool isDataUri(std::string_view uri) { return uri.size() >= 5 && uri.substr(0, 5) == "data:"; }

size_t dataUriPayload(std::string_view uri) {
    if (!isDataUri(uri)) return std::string_view::npos;
    const size_t comma = uri.find(',');
    if (comma == std::string_view::npos || comma < 7 || uri.substr(comma - 7, 7) != ";base64")
        return std::string_view::npos;
    return comma + 1;
}

bool decodeDataUri(std::string_view uri, std::string& bytes, std::string* why) {
    const size_t payload = dataUriPayload(uri);
    if (payload == std::string_view::npos) {
        if (why) *why = "is not a base64 data: URI (expected data:...;base64,...)";
        return false;
    }
    size_t bad_at = 0;
    if (!decodeBase64(uri.substr(payload), bytes, &bad_at)) {
        if (why)
            *why = "is not valid base64: character " + std::to_string(payload + bad_at) + " is '" +
                   printable(uri.substr(payload + bad_at, 1)) + "'";
        return false;
    }
    return true;
}

std::string uriScheme(std::string_view uri) {
    for (size_t i = 0; i < uri.size(); ++i) {
        const char c = uri[i];
        const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
        if (c == ':') return i > 0 ? std::string(uri.substr(0, i)) : std::string();
        if (!(alpha || (i > 0 && ((c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.')))) break;
    }
    return {};
}

bool relativeUriToPath(std::string_view uri, std::string& path, std::string& why) {
    path.clear();
    if (uri.empty()) {
        why = "is empty";
        return false;
    }
    const std::string scheme = uriScheme(uri);
    if (!scheme.empty()) {
        why = "uses the scheme '" + scheme + ":'; only data: URIs and relative paths are allowed";
        return false;
    }
    if (uri[0] == '/' || uri[0] == '\\') {
        why = "is an absolute path; only paths relative to the input's folder are allowed";
        return false;
    }
    for (size_t i = 0; i < uri.size(); ++i) {
        const char c = uri[i];
        if (c == '?' || c == '#') {
            why = std::string("has a ") + (c == '?' ? "query ('?')" : "fragment ('#')") +
                  ", which names no file; write it percent-encoded (" + (c == '?' ? "%3F" : "%23") +
                  ") if it is part of the file name";
            return false;
        }
        if (c == '%') {
            const int hi = i + 2 < uri.size() ? hexValue(uri[i + 1]) : -1;
            const int lo = hi >= 0 ? hexValue(uri[i + 2]) : -1;
            if (hi < 0 || lo < 0) {
                why = "has a malformed percent escape at character " + std::to_string(i);
                return false;
            }
            path.push_back(static_cast<char>(hi * 16 + lo));
            i += 2;
        } else {
            path.push_back(c);  // '+' is a '+' (RFC 3986), not a space
        }
    }
    if (path.find('\0') != std::string::npos) {
        why = "contains a NUL character";
        return false;
    }
    if (path[0] == '/' || fs::path(path).is_absolute()) {
        why = "is an absolute path once decoded; only paths relative to the input's folder are allowed";
        return false;
    }
    return true;
}

bool isRelativeUri(std::string_view uri) {
    std::string path, why;
    return relativeUriToPath(uri, path, why);
}

bool uriToPath(std::string_view uri, fs::path& path) {
    std::string decoded, why;
    if (!relativeUriToPath(uri, decoded, why)) return false;
    path = fs::path(decoded);
    return true;
}

std::string pathToUri(const fs::path& path) {
    static constexpr char kHex[] = "0123456789ABCDEF";
    std::string out;
    for (char raw : path.generic_string()) {
        const auto c = static_cast<unsigned char>(raw);
        const bool keep = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
                          c == '.' || c == '_' || c == '~' || c == '/';
        if (keep) {
            out.push_back(static_cast<char>(c));
        } else {
            out.push_back('%');
            out.push_back(kHex[c >> 4]);
            out.push_back(kHex[c & 15]);
        }
    }
    return out;
}

std::string rebaseUri(const std::string& uri, const fs::path& from_folder, const fs::path& to_folder) {
    fs::path relative;
    if (!uriToPath(uri, relative)) return uri;
    std::error_code ec;
    const fs::path from = fs::absolute(from_folder, ec).lexically_normal();
    if (ec) return uri;
    const fs::path to = fs::absolute(to_folder, ec).lexically_normal();
    if (ec) return uri;
    if (from == to) return uri;
    const fs::path target = (from / relative).lexically_normal();
    const fs::path rebased = target.lexically_relative(to);
    if (rebased.empty()) return uri;
    return pathToUri(rebased);
}

std::vector<fs::path> allowedRoots(const std::string& input_path, const std::vector<std::string>& allowed_dirs) {
    std::vector<fs::path> roots;
    std::error_code ec;
    fs::path parent = fs::path(input_path).parent_path();
    if (parent.empty()) parent = ".";
    roots.push_back(fs::weakly_canonical(fs::absolute(parent, ec), ec));
    for (const std::string& dir : allowed_dirs) {
        const fs::path p = fs::weakly_canonical(fs::absolute(dir, ec), ec);
        if (!ec && !p.empty()) roots.push_back(p);
    }
    return roots;
}

namespace {

bool isBelow(const fs::path& canonical, const fs::path& root) {
    auto r = root.begin(), p = canonical.begin();
    for (; r != root.end() && p != canonical.end(); ++r, ++p)
        if (*r != *p) break;
    // A trailing empty component (root written with a final '/') matches anything.
    return r == root.end() || (std::next(r) == root.end() && r->empty());
}

bool isCanonicalInsideRoots(const fs::path& canonical, const std::vector<fs::path>& roots) {
    return std::any_of(roots.begin(), roots.end(), [&](const fs::path& root) { return isBelow(canonical, root); });
}

}  // namespace

bool isInsideRoots(const fs::path& path, const std::vector<fs::path>& roots) {
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(fs::absolute(path, ec), ec);
    if (ec) return false;
    return isCanonicalInsideRoots(canonical, roots);
}

Result<ConfinedFile> readConfined(const std::string& uri, const fs::path& base_dir, const std::vector<fs::path>& roots,
                                  const std::string& file, const std::string& where, uint64_t max_bytes) {
    auto unsafe = [&](const std::string& what) {
        return makeError(ErrorKind::InvalidInput, file, where, "uri '" + shortUri(uri) + "' " + what, "unsafe-uri");
    };
    std::string relative, why;
    if (!relativeUriToPath(uri, relative, why)) return unsafe(why);
    ConfinedFile out;
    out.path = (base_dir / relative).string();
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(fs::absolute(base_dir / relative, ec), ec);
    if (ec || !isCanonicalInsideRoots(canonical, roots))
        return unsafe("resolves outside the input's folder and the allowed directories");
    out.canonical = canonical.string();
    // Open the resolved path without following a final symbolic link (there is none in a canonical path unless it
    // was swapped in since), non-blocking (a FIFO swapped in must not hang us), then check where the descriptor
    // really points: a folder on the way swapped for a link since the check is caught here.
    FileDescriptor opened{::open(out.canonical.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY | O_NOFOLLOW)};
    if (opened.fd < 0) {
        const int err = errno;
        if (err == ELOOP) return unsafe("changed into a symbolic link while it was being read");
        return makeError(ErrorKind::Io, file, where,
                         "cannot read uri '" + shortUri(uri) + "': " + out.path + ": " + std::strerror(err), "io");
    }
    const std::string fd_path = "/proc/self/fd/" + std::to_string(opened.fd);
    std::error_code link_ec;
    const fs::path actual = fs::read_symlink(fd_path, link_ec);
    if (!link_ec && !isCanonicalInsideRoots(actual, roots))
        return unsafe("resolves outside the input's folder and the allowed directories (" + actual.string() + ")");
    InputFileOptions options;
    options.max_bytes = max_bytes;
    auto bytes = readInputFile(link_ec ? out.canonical : fd_path, options, out.path);
    if (!bytes) {
        Error e = bytes.error();
        e.what = "cannot read uri '" + shortUri(uri) + "': " + e.file + ": " + e.what;
        e.file = file;
        e.where = where;
        return e;
    }
    out.bytes = std::move(*bytes);
    return out;
}

Result<std::string> peekInputFile(const std::string& path, size_t count, uint64_t* size) {
    FileDescriptor file{::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY)};
    if (file.fd < 0)
        return makeError(ErrorKind::Io, path, "",
                         std::string("cannot open the file for reading: ") + std::strerror(errno), "io");
    struct stat info {};
    if (::fstat(file.fd, &info) != 0)
        return makeError(ErrorKind::Io, path, "", std::string("cannot stat the file: ") + std::strerror(errno), "io");
    if (S_ISDIR(info.st_mode)) return makeError(ErrorKind::Io, path, "", "is a directory, not a file", "io");
    if (!S_ISREG(info.st_mode))
        return makeError(ErrorKind::Io, path, "",
                         "is not a regular file (a pipe, socket or device); refusing to read it", "not-regular-file");
    if (size) *size = static_cast<uint64_t>(info.st_size);
    std::string bytes(count, '\0');
    size_t done = 0;
    while (done < count) {
        const ssize_t got = ::read(file.fd, bytes.data() + done, count - done);
        if (got < 0 && errno == EINTR) continue;
        if (got < 0)
            return makeError(ErrorKind::Io, path, "", std::string("read error: ") + std::strerror(errno), "io");
        if (got == 0) break;
        done += static_cast<size_t>(got);
    }
    bytes.resize(done);
    return bytes;
}

Status checkGltfHeader(const std::string& path, const std::string& file) {
    uint64_t size = 0;
    auto head = peekInputFile(path, 64, &size);
    if (!head) return head.error();
    if (size > kMaxInputFileBytes)
        return makeError(
            ErrorKind::InvalidInput, file, "",
            "the file has " + std::to_string(size) + " bytes; the limit is " + std::to_string(kMaxInputFileBytes),
            "file-too-large");
    if (head->empty()) return makeError(ErrorKind::InvalidInput, file, "", "the file is empty (0 bytes)", "empty");
    const std::string_view h(*head);
    if (h.size() >= 4 && readU32(h, 0) == kGlbMagic) {
        if (h.size() < 12) return splitGlb(h, file).error();  // the same "truncated" message as a full read
        const uint32_t version = readU32(h, 4);
        if (version != 2) return splitGlb(h, file).error();
        const uint64_t length = readU32(h, 8);
        if (length > size)
            return makeError(
                ErrorKind::InvalidInput, file, "GLB",
                "truncated: the header says " + std::to_string(length) + " bytes, the file has " + std::to_string(size),
                "bad-glb");
        return Ok{};
    }
    if (hasGlbExtension(file)) return splitGlb(h, file).error();
    size_t at = h.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
    while (at < h.size() && (h[at] == ' ' || h[at] == '\t' || h[at] == '\r' || h[at] == '\n'))
        ++at;
    if (at < h.size() && h[at] != '{')
        return makeError(ErrorKind::InvalidInput, file, "",
                         "is neither GLB (no 'glTF' magic) nor glTF JSON: the glTF JSON is not an object (the first "
                         "character is '" +
                             printable(h.substr(at, 1)) + "', not '{'; a JSON syntax error if it is meant as JSON)",
                         "json-syntax");
    return Ok{};
}

}  // namespace proxycook::gltf_container
