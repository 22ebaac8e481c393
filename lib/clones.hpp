#pragma once
// Functions compiled several times, for wider vector units and for baseline
// x86-64, the copy chosen when the program loads, by the CPU (GCC's
// target_clones). The project compiles with -ffp-contract=off
// (CMakeLists.txt), so no copy contracts a * b + c into an FMA and every
// copy gives the same bits: IEEE addition, multiplication, division and
// square root round alike at every vector width (tests/data/dem-golden.md5
// holds dem's; cellify's counts are integers from the same arithmetic).
// Clang 14, which builds the fuzz targets, does not multiversion templates,
// and other CPUs have neither: there the functions are compiled once, for
// the baseline, with the same bits.
//
// VT_CLONES (the simulator's sweeps and contact laws): x86-64-v4 (AVX-512
// with its 32 vector registers) and AVX2. The x86-64-v4 copy gave the same
// bits, 2 % less time frictionless and 5 % less with friction (paired
// runs, docs/performance.md, session 10; session 7's three runs each had
// not told it from the AVX2 copy). The copy has FMA instructions, which
// -ffp-contract=off keeps it from using.
// VT_VECTOR_CLONES (the stream readers' and cellify's per-particle loops):
// AVX-512 as well, which made bench-cellify 1.3 times faster there.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define VT_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#define VT_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define VT_CLONES
#define VT_VECTOR_CLONES
#endif

// The hand-written AVX-512 paths beside the clones (the neighbour list's
// wide sweep, the contact records) need AVX-512 F and VL: whether this CPU
// has them, asked once. Only where those paths are compiled (x86-64, GCC or
// Clang).
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
namespace vt {
inline bool cpu_has_avx512_vl() {
    static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
    return has;
}
}  // namespace vt
#endif
