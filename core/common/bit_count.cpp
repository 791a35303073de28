#include "core/common/bit_count.h"

namespace prismcad {

// Each function twice: with the popcnt instruction, chosen at load time where the processor has it,
// and for the baseline target (a library call per word).
#if defined(__x86_64__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define PC_POPCNT_CLONES __attribute__((target_clones("popcnt", "default")))
#endif
#endif
#ifndef PC_POPCNT_CLONES
#define PC_POPCNT_CLONES
#endif

PC_POPCNT_CLONES long count_bits(const uint64_t* a, size_t words) {
  long c = 0;
  for (size_t w = 0; w < words; ++w) c += __builtin_popcountll(a[w]);
  return c;
}

PC_POPCNT_CLONES void count_and_or(const uint64_t* a, const uint64_t* b, size_t words, long& inter, long& uni) {
  long i = 0, u = 0;
  for (size_t w = 0; w < words; ++w) {
    i += __builtin_popcountll(a[w] & b[w]);
    u += __builtin_popcountll(a[w] | b[w]);
  }
  inter = i;
  uni = u;
}

PC_POPCNT_CLONES void column_deltas(const uint64_t* on, const uint64_t* off, const uint64_t* in, size_t cols, size_t W, int32_t* di,
                                    int32_t* du) {
  for (size_t c = 0; c < cols; ++c) {
    int32_t a = 0, b = 0;
    for (size_t w = 0; w < W; ++w) {
      const size_t x = c * W + w;
      a += __builtin_popcountll(on[x] & in[x]) - __builtin_popcountll(off[x] & in[x]);
      b += __builtin_popcountll(on[x] | in[x]) - __builtin_popcountll(off[x] | in[x]);
    }
    di[c] += a;
    du[c] += b;
  }
}

}  // namespace prismcad
