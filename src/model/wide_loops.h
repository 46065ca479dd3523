#pragma once
// The string model's innermost loops are compiled twice, for AVX2 + FMA (x86-64-v3) and for the
// baseline the build targets, and the loader picks the one this CPU runs (GCC and Clang function
// multi-versioning): one portable binary that still uses the wide units where they exist. The
// two differ only in rounding (FMA), far below any tolerance of the tests.
#if defined(__x86_64__) && defined(__GNUC__)
#define WIREWAVE_WIDE_LOOP __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define WIREWAVE_WIDE_LOOP
#endif
