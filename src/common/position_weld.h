// common: exact welding of positions by hashing (used by the STL reader and the mass stage's topology analysis).
//
// Two positions weld when their coordinates compare equal as doubles (so -0 and +0 weld; NaN never welds, not even
// with itself). Distinct positions are numbered in order of first appearance, so the result depends only on the
// input order, never on the hash: the same input gives the same numbering on every run and platform.
// Expected O(1) per position (open addressing, linear probing, load factor at most 1/2).
#pragma once

#include <cstdint>
#include <vector>

#include "common/geometry.h"

namespace proxycook {

class PositionWelder {
public:
    // `expected_distinct`: how many distinct positions to size the table for (it grows beyond that as needed).
    explicit PositionWelder(size_t expected_distinct = 0);

    // The number of `p` among the distinct positions seen so far (a new number when it is new).
    // At most 2^32 - 1 distinct positions (the index type of the meshes); the caller bounds its input.
    uint32_t add(const Vec3& p);

    // A hint that `p` will be added soon: loads its table slot into the cache. No effect on results.
    void prefetch(const Vec3& p) const;

    size_t size() const { return positions_.size(); }
    const std::vector<Vec3>& positions() const { return positions_; }
    // Moves the distinct positions out; the welder is empty afterwards.
    std::vector<Vec3> takePositions();

private:
    struct Slot {
        uint32_t index = kEmpty;  // into positions_
        uint32_t tag = 0;         // high bits of the hash, so most mismatches need no position load
    };
    static constexpr uint32_t kEmpty = 0xffffffffu;

    static uint64_t hashOf(const Vec3& p);
    void rehash(size_t capacity);

    std::vector<Vec3> positions_;
    std::vector<Slot> slots_;
    size_t mask_ = 0;
};

}  // namespace proxycook
