// BLENDMETRIC_VECTOR_CLONES before a hot, vectorisable function: GCC compiles it twice,
// for the x86-64 baseline (SSE2) and for x86-64-v3 (AVX2 + FMA), and picks one at load
// time by the CPU, so the package stays portable and runs 4-wide where it can. Results
// of the two may differ in the last bits (FMA rounds once). Elsewhere it is empty.
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define BLENDMETRIC_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define BLENDMETRIC_VECTOR_CLONES
#endif
