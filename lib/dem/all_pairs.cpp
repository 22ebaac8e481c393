#include "dem/all_pairs.hpp"

#include "clones.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define VT_WIDE_ALL_PAIRS 1
#endif

namespace vt {

#ifdef VT_WIDE_ALL_PAIRS
namespace {

// The kept lanes' indices are packed by a compress to a register and
// stored as a whole block, as the wide window does (sweep.cpp). The lanes
// past n read the padding, whose NaN reach keeps none of them, so that no
// block needs a mask.
__attribute__((target("avx512f,avx512vl,popcnt"))) std::size_t all_pairs(const double* x, const double* y,
                                                                         const double* h, std::size_t n,
                                                                         std::uint32_t* first, std::uint32_t* second,
                                                                         std::uint32_t* run_end) {
    const __m256i lanes = _mm256_setr_epi32(1, 2, 3, 4, 5, 6, 7, 8), eight = _mm256_set1_epi32(8);
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const __m512d xi = _mm512_set1_pd(x[i]), yi = _mm512_set1_pd(y[i]), hi = _mm512_set1_pd(h[i]);
        const __m256i vi = _mm256_set1_epi32(static_cast<int>(i));
        __m256i ids = _mm256_add_epi32(vi, lanes);  // i + 1 ... i + 8
        for (std::size_t b = i + 1; b < n; b += 8) {
            const __m512d dx = _mm512_sub_pd(_mm512_loadu_pd(x + b), xi);
            const __m512d dy = _mm512_sub_pd(_mm512_loadu_pd(y + b), yi);
            const __m512d reach = _mm512_add_pd(hi, _mm512_loadu_pd(h + b));
            const __m512d d2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
            const __mmask8 keep = _mm512_cmp_pd_mask(d2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(first + m), vi);
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(second + m), _mm256_maskz_compress_epi32(keep, ids));
            m += static_cast<std::size_t>(_mm_popcnt_u32(keep));
            ids = _mm256_add_epi32(ids, eight);
        }
        run_end[i] = static_cast<std::uint32_t>(m);
    }
    return m;
}

}  // namespace

AllPairs wide_all_pairs() { return cpu_has_avx512_vl() ? all_pairs : nullptr; }
#else
AllPairs wide_all_pairs() { return nullptr; }
#endif

}  // namespace vt
