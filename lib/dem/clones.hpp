#pragma once
// VT_CLONES: compile a function twice, for AVX2 and for baseline x86-64,
// the copy chosen when the program loads, by the CPU (GCC's
// target_clones). avx2 brings no FMA, so nothing is contracted and both
// copies give the same bits (tests/data/dem-golden.md5 holds them). Clang
// 14, which builds the fuzz targets, does not multiversion templates, and
// other CPUs have no AVX2: there the functions are compiled once, for the
// baseline, with the same bits.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define VT_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define VT_CLONES
#endif
