// SHA-256 (FIPS 180-4) of a byte string, for the collision-proxy "source.sha256" field. Internal to io.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace proxycook {

// Raw 32-byte digest.
std::array<uint8_t, 32> computeSha256(const void* data, size_t size);
// Lowercase hex digest (64 characters).
std::string computeSha256Hex(std::string_view bytes);

}  // namespace proxycook
