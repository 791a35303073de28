#pragma once
// Bit counts over packed occupancy words, the inner loops of every IoU the pipeline evaluates (the 64³
// refinement, the fine refinement's objective). Without -mpopcnt (the default x86-64 target) each
// __builtin_popcountll is a library call; these loops are compiled twice and the processor's own
// instruction is used where it has one (bit_count.cpp).

#include <cstddef>
#include <cstdint>

namespace prismcad {

/// Bits set in a[0, words).
long count_bits(const uint64_t* a, size_t words);

/// Bits set in a & b (`inter`) and in a | b (`uni`) over [0, words).
void count_and_or(const uint64_t* a, const uint64_t* b, size_t words, long& inter, long& uni);

/// Per column of W words (cols columns): adds to di[c] and du[c] the change of the intersection and of
/// the union with `in` from `off` to `on`.
void column_deltas(const uint64_t* on, const uint64_t* off, const uint64_t* in, size_t cols, size_t W, int32_t* di, int32_t* du);

}  // namespace prismcad
