#include "dem/springs.hpp"

#include "clones.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define VT_WIDE_SPRINGS 1
#endif

namespace vt {

void carry_springs_walk(const SpringLists& l, double* __restrict xi) {
    // Locals, which the compiler keeps in registers: xi's stores might
    // alias the lists.
    const std::uint32_t* __restrict first = l.first;
    const std::uint32_t* __restrict second = l.second;
    const std::uint32_t* __restrict old_first = l.old_first;
    const std::uint32_t* __restrict old_second = l.old_second;
    const double* __restrict old_xi = l.old_xi;
    const std::size_t m = l.m, old = l.old;
    for (std::size_t p = 0, q = 0; p < m && q < old;) {
        const std::uint64_t a = (std::uint64_t{first[p]} << 32) | second[p];
        const std::uint64_t b = (std::uint64_t{old_first[q]} << 32) | old_second[q];
        xi[p] = a == b ? old_xi[q] : xi[p];
        p += a <= b;
        q += b <= a;
    }
}

#ifdef VT_WIDE_SPRINGS
namespace {

__attribute__((target("avx512f,avx512vl,popcnt"))) void wide_carry(const SpringLists& l,
                                                                  std::uint32_t* __restrict scratch,
                                                                  double* __restrict xi) {
    const std::uint32_t* __restrict second = l.second;
    const std::uint32_t* __restrict run_end = l.run_end;
    const std::uint32_t* __restrict old_first = l.old_first;
    const std::uint32_t* __restrict old_second = l.old_second;
    const double* __restrict old_xi = l.old_xi;
    const std::size_t old = l.old;
    // The old pairs whose springs are not +0 (their bits are not all zero),
    // eight at a time, compressed into scratch without a branch.
    const __m256i lanes = _mm256_set_epi32(7, 6, 5, 4, 3, 2, 1, 0);
    std::size_t c = 0;
    for (std::size_t q = 0; q < old; q += 8) {
        const __mmask8 valid = old - q >= 8 ? 0xFF : static_cast<__mmask8>((1u << (old - q)) - 1);
        const __m512i bits = _mm512_maskz_loadu_epi64(valid, old_xi + q);
        const __mmask8 set = _mm512_mask_test_epi64_mask(valid, bits, bits);
        const __m256i index = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(q)), lanes);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(scratch + c), _mm256_maskz_compress_epi32(set, index));
        c += static_cast<std::size_t>(_mm_popcnt_u32(set));
    }
    // Each among its first disk's run of second disks, sixteen at a time
    // (a masked load reads nothing past the run); a run is nearly always
    // one block, and the pair nearly always there.
    for (std::size_t t = 0; t < c; ++t) {
        const std::uint32_t p = scratch[t], i = old_first[p];
        const __m512i j = _mm512_set1_epi32(static_cast<int>(old_second[p]));
        const std::size_t end = run_end[i];
        for (std::size_t a = i > 0 ? run_end[i - 1] : 0; a < end; a += 16) {
            const __mmask16 in = end - a >= 16 ? 0xFFFF : static_cast<__mmask16>((1u << (end - a)) - 1);
            const __mmask16 hit = _mm512_mask_cmpeq_epi32_mask(in, _mm512_maskz_loadu_epi32(in, second + a), j);
            if (hit) {
                xi[a + static_cast<unsigned>(__builtin_ctz(hit))] = old_xi[p];
                break;
            }
        }
    }
}

}  // namespace

SpringCarry wide_spring_carry() { return cpu_has_avx512_vl() ? wide_carry : nullptr; }
#else
SpringCarry wide_spring_carry() { return nullptr; }
#endif

}  // namespace vt
