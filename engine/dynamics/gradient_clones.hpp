#pragma once
// GS_GRADIENT_CLONES marks a gradient-only kernel (plain loops over fixed-size arrays) that
// GCC compiles twice, for the x86-64 baseline and for x86-64-v3 (AVX2 and FMA, with a · b + c
// contracted into one rounding), the copy chosen once at load time from the CPU (an ifunc,
// GCC's target_clones). So the default build still runs on any x86-64 and uses wider vectors
// where the CPU has them. Only derivatives go through such kernels, never a value: the values
// of an evaluation are bit-identical on every CPU, the derivatives agree to rounding
// (docs/performance-history.md). Other compilers and targets get the one baseline copy.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(GAITSTUDIO_NO_GRADIENT_CLONES)
#define GS_GRADIENT_CLONES \
  __attribute__((target_clones("arch=x86-64-v3", "default"), optimize("fp-contract=fast")))
#else
#define GS_GRADIENT_CLONES
#endif

namespace gs::simd {
/// Four doubles (GCC's vector extension, also in Clang): two SSE2 operations in the baseline
/// copy of a GS_GRADIENT_CLONES kernel, one AVX2 operation in the x86-64-v3 copy. Loads and
/// stores go through memcpy (unaligned, no aliasing question).
typedef double V4 __attribute__((vector_size(4 * sizeof(double))));
}  // namespace gs::simd

/// Statement macros rather than functions: a function taking or returning a V4 would have a
/// different ABI in the two copies.
#define GS_LOAD4(dst, src) __builtin_memcpy(&(dst), (src), sizeof(::gs::simd::V4))
#define GS_STORE4(dst, src) __builtin_memcpy((dst), &(src), sizeof(::gs::simd::V4))
