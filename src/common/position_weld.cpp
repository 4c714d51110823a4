#include "common/position_weld.h"

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <cstring>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace proxycook {

namespace {

size_t capacityFor(size_t count) { return std::bit_ceil(std::max<size_t>(16, 2 * count)); }

constexpr size_t kHugePage = size_t(2) << 20;

}  // namespace

void adviseHugePages(const void* data, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    // Only the 2 MiB-aligned part of the block can be backed by huge pages.
    const auto begin = reinterpret_cast<uintptr_t>(data);
    const uintptr_t aligned = (begin + kHugePage - 1) & ~uintptr_t(kHugePage - 1);
    if (bytes >= 2 * kHugePage && aligned + kHugePage <= begin + bytes)
        ::madvise(reinterpret_cast<void*>(aligned), (begin + bytes - aligned) & ~uintptr_t(kHugePage - 1),
                  MADV_HUGEPAGE);
#else
    (void)data;
    (void)bytes;
#endif
}

void PositionWelder::FreeSlots::operator()(Slot* slots) const { std::free(slots); }

PositionWelder::PositionWelder(size_t expected_distinct) {
    positions_.reserve(expected_distinct);
    adviseHugePages(positions_.data(), positions_.capacity() * sizeof(Vec3));
    rehash(capacityFor(expected_distinct));
}

uint32_t PositionWelder::add(const Vec3& p, uint64_t hash) {
    const auto tag = static_cast<uint32_t>(hash);
    for (size_t i = hash >> shift_;; i = (i + 1) & mask_) {
        Slot& slot = slots_[i];
        if (slot.index_plus_one == 0) {
            const auto index = static_cast<uint32_t>(positions_.size());
            slot = {index + 1, tag};
            positions_.push_back(p);
            if (2 * positions_.size() > capacity_) rehash(2 * capacity_);
            return index;
        }
        if (slot.tag == tag && positions_[slot.index_plus_one - 1] == p) return slot.index_plus_one - 1;
    }
}

void PositionWelder::rehash(size_t capacity) {
    // calloc: a large block comes fresh from the kernel already zeroed (an empty table) and is not written here.
    void* memory = std::calloc(capacity, sizeof(Slot));
    if (memory == nullptr) throw std::bad_alloc();
    adviseHugePages(memory, capacity * sizeof(Slot));
    slots_.reset(static_cast<Slot*>(memory));
    capacity_ = capacity;
    mask_ = capacity - 1;
    shift_ = 64 - std::countr_zero(capacity);
    for (size_t k = 0; k < positions_.size(); ++k) {
        const uint64_t h = hashOf(positions_[k]);
        size_t i = h >> shift_;
        while (slots_[i].index_plus_one != 0)
            i = (i + 1) & mask_;
        slots_[i] = {static_cast<uint32_t>(k + 1), static_cast<uint32_t>(h)};
    }
}

std::vector<Vec3> PositionWelder::takePositions() {
    std::vector<Vec3> out = std::move(positions_);
    positions_.clear();
    rehash(16);
    return out;
}

}  // namespace proxycook
