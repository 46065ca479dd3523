#pragma once
// The string model's innermost loops are compiled twice, for AVX2 + FMA (x86-64-v3) and for the
// baseline the build targets, and the loader picks the one this CPU runs (GCC and Clang function
// multi-versioning): one portable binary that still uses the wide units where they exist. The
// two differ only in rounding (FMA), far below any tolerance of the tests. The sanitizer build
// defines WIREWAVE_BASELINE_LOOPS, so that the tests run the baseline there.
#include <cstring>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(WIREWAVE_BASELINE_LOOPS)
#define WIREWAVE_WIDE_LOOP __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define WIREWAVE_WIDE_LOOP
#endif

namespace wirewave::wide {

// Four doubles at any alignment (GCC/Clang vector extension): one ymm register in the AVX2 clone,
// two xmm in the baseline. The helpers are always inlined, so no vector crosses a call; GCC's
// note that such a call's ABI would differ without AVX is moot (it is raised where they are
// used, so it is off for the files that include this one).
#pragma GCC diagnostic ignored "-Wpsabi"
typedef double v4 __attribute__((vector_size(32), aligned(8)));
inline __attribute__((always_inline)) v4 load4(const double* p) {
  v4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline __attribute__((always_inline)) void store4(double* p, v4 v) { std::memcpy(p, &v, sizeof v); }
inline __attribute__((always_inline)) v4 splat4(double x) { return v4{x, x, x, x}; }
inline __attribute__((always_inline)) double sum4(v4 v) { return (v[0] + v[2]) + (v[1] + v[3]); }

}  // namespace wirewave::wide
