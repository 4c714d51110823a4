#include "common/position_weld.h"

#include <algorithm>
#include <bit>
#include <cstring>

namespace proxycook {

namespace {

// The bits of v with -0 made +0 (they compare equal, so they must hash equal).
uint64_t bitsOf(double v) {
    v += 0.0;
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    return bits;
}

uint64_t mix(uint64_t h) {
    h ^= h >> 32;
    h *= 0xd6e8feb86659fd93ull;
    h ^= h >> 32;
    return h;
}

size_t capacityFor(size_t count) { return std::bit_ceil(std::max<size_t>(16, 2 * count)); }

}  // namespace

PositionWelder::PositionWelder(size_t expected_distinct) {
    positions_.reserve(expected_distinct);
    rehash(capacityFor(expected_distinct));
}

uint64_t PositionWelder::hashOf(const Vec3& p) {
    uint64_t h = mix(bitsOf(p.x) * 0x9e3779b97f4a7c15ull);
    h = mix(h ^ bitsOf(p.y));
    return mix((h ^ bitsOf(p.z)) * 0x9e3779b97f4a7c15ull);
}

void PositionWelder::prefetch(const Vec3& p) const { __builtin_prefetch(&slots_[hashOf(p) & mask_]); }

uint32_t PositionWelder::add(const Vec3& p) {
    const uint64_t h = hashOf(p);
    const auto tag = static_cast<uint32_t>(h >> 32);
    for (size_t i = h & mask_;; i = (i + 1) & mask_) {
        Slot& slot = slots_[i];
        if (slot.index == kEmpty) {
            const auto index = static_cast<uint32_t>(positions_.size());
            slot = {index, tag};
            positions_.push_back(p);
            if (2 * positions_.size() > slots_.size()) rehash(2 * slots_.size());
            return index;
        }
        if (slot.tag == tag && positions_[slot.index] == p) return slot.index;
    }
}

void PositionWelder::rehash(size_t capacity) {
    slots_.assign(capacity, Slot{});
    mask_ = capacity - 1;
    for (size_t k = 0; k < positions_.size(); ++k) {
        const uint64_t h = hashOf(positions_[k]);
        size_t i = h & mask_;
        while (slots_[i].index != kEmpty)
            i = (i + 1) & mask_;
        slots_[i] = {static_cast<uint32_t>(k), static_cast<uint32_t>(h >> 32)};
    }
}

std::vector<Vec3> PositionWelder::takePositions() {
    std::vector<Vec3> out = std::move(positions_);
    positions_.clear();
    rehash(16);
    return out;
}

}  // namespace proxycook
