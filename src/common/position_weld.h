// common: exact welding of positions by hashing (used by the STL reader and the mass stage's topology analysis).
//
// Two positions weld when their coordinates compare equal as doubles (so -0 and +0 weld; NaN never welds, not even
// with itself). Distinct positions are numbered in order of first appearance, so the result depends only on the
// input order, never on the hash: the same input gives the same numbering on every run and platform.
// Expected O(1) per position: open addressing with linear probing at a load factor of at most 1/2.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "common/geometry.h"

namespace proxycook {

class PositionWelder {
public:
    // `expected_distinct`: how many distinct positions to size the table for (it grows beyond that as needed).
    explicit PositionWelder(size_t expected_distinct = 0);

    // The number of `p` among the distinct positions seen so far (a new number when it is new).
    // At most 2^32 - 2 distinct positions (the index type of the meshes); the caller bounds its input.
    uint32_t add(const Vec3& p) { return add(p, hashOf(p)); }
    // The same with `hash` = hashOf(p), for callers that computed it ahead (to prefetch).
    uint32_t add(const Vec3& p, uint64_t hash);

    static uint64_t hashOf(const Vec3& p);
    // A hint that a position with this hash will be added soon: loads its table slot. No effect on results.
    void prefetch(uint64_t hash) const;

    size_t size() const { return positions_.size(); }
    const std::vector<Vec3>& positions() const { return positions_; }
    // Moves the distinct positions out; the welder is empty afterwards.
    std::vector<Vec3> takePositions();

private:
    struct Slot {
        uint32_t index_plus_one;  // into positions_, + 1; 0 = empty (so a zeroed block is an empty table)
        uint32_t tag;             // low bits of the hash, so most mismatches need no position load
    };
    struct FreeSlots {
        void operator()(Slot* slots) const;
    };

    void rehash(size_t capacity);

    std::vector<Vec3> positions_;
    // The table: a power of two of slots. Large tables are asked to be backed by huge pages (Linux), since every
    // lookup lands on a random slot and with 4 KiB pages most of them would also miss the TLB.
    std::unique_ptr<Slot[], FreeSlots> slots_;
    size_t capacity_ = 0;
    size_t mask_ = 0;
    int shift_ = 64;  // slot of a hash: hash >> shift_
};

}  // namespace proxycook
