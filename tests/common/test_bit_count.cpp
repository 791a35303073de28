// Bit counts over packed words (core/common/bit_count.h): the same counts as a bit-by-bit loop, on
// random words and on the edge cases (no words, all bits set), whichever build of the loops the
// processor runs.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "core/common/bit_count.h"

using namespace prismcad;

namespace {

long naive(uint64_t w) {
  long c = 0;
  for (int b = 0; b < 64; ++b) c += long((w >> b) & 1u);
  return c;
}

std::vector<uint64_t> random_words(size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<uint64_t> w(n);
  for (uint64_t& x : w) x = rng();
  return w;
}

}  // namespace

TEST(BitCount, CountsMatchABitByBitLoop) {
  const size_t n = 1000;
  const std::vector<uint64_t> a = random_words(n, 1), b = random_words(n, 2);
  long ca = 0, ci = 0, cu = 0;
  for (size_t i = 0; i < n; ++i) {
    ca += naive(a[i]);
    ci += naive(a[i] & b[i]);
    cu += naive(a[i] | b[i]);
  }
  EXPECT_EQ(count_bits(a.data(), n), ca);
  long inter = -1, uni = -1;
  count_and_or(a.data(), b.data(), n, inter, uni);
  EXPECT_EQ(inter, ci);
  EXPECT_EQ(uni, cu);
  // No words, and every bit set.
  EXPECT_EQ(count_bits(a.data(), 0), 0);
  count_and_or(a.data(), b.data(), 0, inter, uni);
  EXPECT_EQ(inter, 0);
  EXPECT_EQ(uni, 0);
  const std::vector<uint64_t> full(7, ~uint64_t(0));
  EXPECT_EQ(count_bits(full.data(), full.size()), 7 * 64);
}

TEST(BitCount, ColumnDeltasAddTheChangeOfIntersectionAndUnion) {
  // 50 columns of 3 words: on, off and in random; the deltas are added to what is there.
  const size_t cols = 50, W = 3, n = cols * W;
  const std::vector<uint64_t> on = random_words(n, 3), off = random_words(n, 4), in = random_words(n, 5);
  std::vector<int32_t> di(cols, 10), du(cols, -10);
  column_deltas(on.data(), off.data(), in.data(), cols, W, di.data(), du.data());
  for (size_t c = 0; c < cols; ++c) {
    long a = 0, b = 0;
    for (size_t w = 0; w < W; ++w) {
      const size_t x = c * W + w;
      a += naive(on[x] & in[x]) - naive(off[x] & in[x]);
      b += naive(on[x] | in[x]) - naive(off[x] | in[x]);
    }
    EXPECT_EQ(di[c], 10 + a) << c;
    EXPECT_EQ(du[c], -10 + b) << c;
  }
}
