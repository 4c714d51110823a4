// SHA-256 through OpenSSL's libcrypto (EVP, one shot): its x86-64 code uses the SHA extensions or AVX2 where the
// processor has them, several times the speed of a portable implementation, and it is the reference everyone
// trusts. Errors cannot happen for an in-memory buffer with a built-in digest; if EVP_Digest still reports one,
// that is a broken library, and the all-zero digest never matches a real input's.
#include "io/sha256.h"

#include <openssl/evp.h>

namespace proxycook {

std::array<uint8_t, 32> computeSha256(const void* data, size_t size) {
    std::array<uint8_t, 32> digest{};
    unsigned int length = 0;
    if (EVP_Digest(data, size, digest.data(), &length, EVP_sha256(), nullptr) != 1 || length != digest.size())
        digest.fill(0);
    return digest;
}

std::string computeSha256Hex(std::string_view bytes) {
    static const char kHex[] = "0123456789abcdef";
    const std::array<uint8_t, 32> digest = computeSha256(bytes.data(), bytes.size());
    std::string hex(64, '0');
    for (size_t i = 0; i < digest.size(); ++i) {
        hex[2 * i] = kHex[digest[i] >> 4];
        hex[2 * i + 1] = kHex[digest[i] & 15];
    }
    return hex;
}

}  // namespace proxycook
