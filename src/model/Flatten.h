#pragma once
// OSCLAB_FLATTEN marks a function run at every servo tick or dynamics stage whose calls are all
// to be inlined into it (GCC's and Clang's `flatten`). At -O2 GCC leaves many of Eigen's small
// fixed-size products, assignments and block constructors as calls: the profile of the full set
// (docs/performance.md, issue 30's third step) had a fifth of its time in them. Inlined, the
// arithmetic is the same operations in the same order on the same doubles (no fused multiply-add
// or reassociation without -march or -ffast-math), so no result changes; the bit-for-bit tests and
// the studies' byte comparisons check that.
#if defined(__GNUC__) || defined(__clang__)
#define OSCLAB_FLATTEN __attribute__((flatten))
#else
#define OSCLAB_FLATTEN
#endif
