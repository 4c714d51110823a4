// common: exact welding of positions by hashing (used by the STL reader and the mass stage's topology analysis).
//
// Two positions weld when their coordinates compare equal as doubles (so -0 and +0 weld; NaN never welds, not even
// with itself). Distinct positions are numbered in order of first appearance, so the result depends only on the
// input order, never on the hash: the same input gives the same numbering on every run and platform.
// Expected O(1) per position: open addressing with linear probing at a load factor of at most 1/2.
#pragma once

#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "common/geometry.h"

namespace proxycook {

// A hint that the block [data, data + bytes) be backed by 2 MiB pages (Linux transparent huge pages, its aligned part
// only; no effect elsewhere or on small blocks). Call it before the block's pages are first touched (a fresh large
// allocation, such as a vector's reserve): a big array filled or probed at random then takes 1/512 of the page faults
// and TLB misses. Never changes a result.
void adviseHugePages(const void* data, size_t bytes);

class PositionWelder {
public:
    // `expected_distinct`: how many distinct positions to size the table for (it grows beyond that as needed).
    explicit PositionWelder(size_t expected_distinct = 0);

    // The number of `p` among the distinct positions seen so far (a new number when it is new).
    // At most 2^32 - 2 distinct positions (the index type of the meshes); the caller bounds its input.
    uint32_t add(const Vec3& p) { return add(p, hashOf(p)); }
    // The same with `hash` = hashOf(p), for callers that computed it ahead (to prefetch).
    uint32_t add(const Vec3& p, uint64_t hash);

    // The high and low halves of a 128-bit product, folded (as in wyhash): two multiplications, and every input bit
    // reaches every output bit (doubles converted from float32 have 29 zero low bits, which a plain multiply keeps).
    // Inline: the STL reader hashes every corner it does not find in its memo.
    static uint64_t hashOf(const Vec3& p) {
        const uint64_t h = fold(bitsOf(p.x) ^ 0x9e3779b97f4a7c15ull, bitsOf(p.y) ^ 0xc2b2ae3d27d4eb4full);
        return fold(h ^ bitsOf(p.z), 0x165667b19e3779f9ull);
    }
    // A hint that a position with this hash will be added soon: loads its table slot. No effect on results.
    void prefetch(uint64_t hash) const { __builtin_prefetch(slots_.get() + (hash >> shift_)); }

    size_t size() const { return positions_.size(); }
    const std::vector<Vec3>& positions() const { return positions_; }
    // Moves the distinct positions out; the welder is empty afterwards.
    std::vector<Vec3> takePositions();

private:
    __extension__ typedef unsigned __int128 Uint128;  // GCC and clang; __extension__ keeps -Wpedantic quiet
    static uint64_t fold(uint64_t a, uint64_t b) {
        const Uint128 product = static_cast<Uint128>(a) * b;
        return static_cast<uint64_t>(product) ^ static_cast<uint64_t>(product >> 64);
    }
    // The bits of v with -0 made +0 (they compare equal, so they must hash equal).
    static uint64_t bitsOf(double v) {
        v += 0.0;
        uint64_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        return bits;
    }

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
