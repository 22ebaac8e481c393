#include "dem/sweep.hpp"

#include "clones.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define VT_WIDE_SWEEP 1
#endif

namespace vt {

#ifdef VT_WIDE_SWEEP
namespace {

// sweep_window() eight candidates at a time: the same comparisons (IEEE
// subtraction, multiplication and addition round alike in any register),
// the kept candidates packed by a compress and stored as a whole block
// (compress to a register, then store: a compress straight to memory is
// microcoded on AMD's cores). The window ends at the first lane at or
// above `top`; lanes past it may be the next column's.
__attribute__((target("avx512f,avx512vl,popcnt"))) std::size_t wide_window(
    const SweepColumns& c, std::size_t b, double x, double y, double h, double top, std::uint32_t i,
    std::uint32_t* first, std::uint32_t* second, std::size_t m) {
    // Locals: through `c` every block reloaded the arrays' addresses, since
    // the stores of the pairs might alias them.
    const double *xs = c.xs, *ys = c.ys, *hs = c.hs;
    const std::uint32_t* ids_at = c.ids;
    const __m512d vx = _mm512_set1_pd(x), vy = _mm512_set1_pd(y), vh = _mm512_set1_pd(h), vtop = _mm512_set1_pd(top);
    const __m256i vi = _mm256_set1_epi32(static_cast<int>(i));
    for (;; b += 8) {
        const __m512d yb = _mm512_loadu_pd(ys + b);
        const unsigned out = ~static_cast<unsigned>(_mm512_cmp_pd_mask(yb, vtop, _CMP_LT_OQ)) & 0xFFu;
        const __mmask8 window = static_cast<__mmask8>((out & (0u - out)) - 1u);  // the lanes before the first out
        const __m512d dx = _mm512_sub_pd(_mm512_loadu_pd(xs + b), vx), dy = _mm512_sub_pd(yb, vy);
        const __m512d reach = _mm512_add_pd(vh, _mm512_loadu_pd(hs + b));
        const __m512d d2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
        const __mmask8 keep = _mm512_mask_cmp_pd_mask(window, d2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
        const __m256i ids = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ids_at + b));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(first + m), vi);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(second + m), _mm256_maskz_compress_epi32(keep, ids));
        m += static_cast<std::size_t>(_mm_popcnt_u32(keep));
        if (out) return m;
    }
}

}  // namespace

SweepWindow wide_sweep_window() { return cpu_has_avx512_vl() ? wide_window : nullptr; }
#else
SweepWindow wide_sweep_window() { return nullptr; }
#endif

}  // namespace vt
