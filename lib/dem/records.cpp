#include "dem/records.hpp"

#include "dem/pair_law.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define VT_RECORDS 1
#endif

namespace vt {

#ifdef VT_RECORDS
// GCC 12 warns of its own AVX-512 headers here: the shuffles pass
// _mm512_undefined_pd() as a merge source that all-ones masks discard, and
// it is a variable initialised from itself (`__m512d __Y = __Y;`,
// avx512fintrin.h), which -Wmaybe-uninitialized reports once inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
namespace {

#define VT_AVX512 __attribute__((target("avx512f")))

static_assert(PairBatch::capacity % 8 == 0, "gather() writes whole blocks of eight contacts");

// Eight vectors of eight doubles transposed in registers: a[l][f] becomes
// a[f][l]. Pairs of rows interleaved, then pairs of 128-bit halves, then
// 256-bit halves: 24 shuffles, no memory.
VT_AVX512 inline void transpose8(__m512d* a) {
    const __m512i lo = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0), hi = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
    const __m512d t0 = _mm512_unpacklo_pd(a[0], a[1]), t1 = _mm512_unpackhi_pd(a[0], a[1]);
    const __m512d t2 = _mm512_unpacklo_pd(a[2], a[3]), t3 = _mm512_unpackhi_pd(a[2], a[3]);
    const __m512d t4 = _mm512_unpacklo_pd(a[4], a[5]), t5 = _mm512_unpackhi_pd(a[4], a[5]);
    const __m512d t6 = _mm512_unpacklo_pd(a[6], a[7]), t7 = _mm512_unpackhi_pd(a[6], a[7]);
    const __m512d u0 = _mm512_permutex2var_pd(t0, lo, t2), u1 = _mm512_permutex2var_pd(t0, hi, t2);
    const __m512d u2 = _mm512_permutex2var_pd(t1, lo, t3), u3 = _mm512_permutex2var_pd(t1, hi, t3);
    const __m512d u4 = _mm512_permutex2var_pd(t4, lo, t6), u5 = _mm512_permutex2var_pd(t4, hi, t6);
    const __m512d u6 = _mm512_permutex2var_pd(t5, lo, t7), u7 = _mm512_permutex2var_pd(t5, hi, t7);
    a[0] = _mm512_shuffle_f64x2(u0, u4, 0x44), a[4] = _mm512_shuffle_f64x2(u0, u4, 0xEE);
    a[2] = _mm512_shuffle_f64x2(u1, u5, 0x44), a[6] = _mm512_shuffle_f64x2(u1, u5, 0xEE);
    a[1] = _mm512_shuffle_f64x2(u2, u6, 0x44), a[5] = _mm512_shuffle_f64x2(u2, u6, 0xEE);
    a[3] = _mm512_shuffle_f64x2(u3, u7, 0x44), a[7] = _mm512_shuffle_f64x2(u3, u7, 0xEE);
}

// Eight disks at a time: the eight arrays loaded (past n, zeros), the
// spins multiplied by the radii, transposed into eight records.
VT_AVX512 void build_wide(std::size_t n, const DiskInputs& d, double* __restrict rec) {
    for (std::size_t k = 0; k < n; k += 8) {
        const __mmask8 in = n - k >= 8 ? 0xFF : static_cast<__mmask8>((1u << (n - k)) - 1);
        const __m512d r = _mm512_maskz_loadu_pd(in, d.r + k);
        __m512d a[8] = {_mm512_maskz_loadu_pd(in, d.x + k),  _mm512_maskz_loadu_pd(in, d.y + k),
                        _mm512_maskz_loadu_pd(in, d.px + k), _mm512_maskz_loadu_pd(in, d.py + k),
                        _mm512_mul_pd(_mm512_maskz_loadu_pd(in, d.wp + k), r),
                        _mm512_maskz_loadu_pd(in, d.vx + k), _mm512_maskz_loadu_pd(in, d.vy + k),
                        _mm512_mul_pd(_mm512_maskz_loadu_pd(in, d.w + k), r)};
        transpose8(a);
        for (int l = 0; l < 8; ++l) _mm512_store_pd(rec + 8 * (k + l), a[l]);
    }
}

// A contact's inputs: record j plus record i with the sign of every field
// but the spins flipped (`flip`), x_j + (-x_i) being x_j - x_i exactly, and
// the spins' sum w_j r_j + w_i r_i that of w_i r_i + w_j r_j (IEEE addition
// commutes).
VT_AVX512 inline __m512d contact_inputs(const double* __restrict rec, std::uint32_t i, std::uint32_t j, __m512i flip) {
    const __m512d minus_i = _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(_mm512_load_pd(rec + 8 * i)), flip));
    return _mm512_add_pd(_mm512_load_pd(rec + 8 * j), minus_i);
}

// Eight contacts, transposed, are a block of the batch's arrays; a last
// block of fewer is filled with zeros.
VT_AVX512 void gather_wide(std::size_t c, const std::uint32_t* __restrict touching,
                           const std::uint32_t* __restrict first, const std::uint32_t* __restrict second,
                           const double* __restrict rec, const double* __restrict xi, PairBatch& b) {
    const __m512i flip = _mm512_set_epi64(0, INT64_MIN, INT64_MIN, 0, INT64_MIN, INT64_MIN, INT64_MIN, INT64_MIN);
    double* const out[8] = {b.dx, b.dy, b.dvxp, b.dvyp, b.spinp, b.dvxh, b.dvyh, b.spinh};
    for (std::size_t q = 0; q < c; q += 8) {
        __m512d a[8];
        const std::size_t here = c - q < 8 ? c - q : 8;
        for (std::size_t l = 0; l < 8; ++l) {
            a[l] = _mm512_setzero_pd();
            if (l < here) {
                const std::uint32_t p = touching[q + l];
                b.xi[q + l] = xi[p];
                a[l] = contact_inputs(rec, first[p], second[p], flip);
            }
        }
        transpose8(a);
        for (int f = 0; f < 8; ++f) _mm512_storeu_pd(out[f] + q, a[f]);
    }
}

}  // namespace

bool ContactRecords::available() {
    static const bool cpu = __builtin_cpu_supports("avx512f");
    return cpu;
}

void ContactRecords::build(std::size_t n, const DiskInputs& d) {
    // Whole blocks of eight records, 64-byte aligned.
    const std::size_t blocks = (n + 7) / 8;
    if (storage_.size() < fields * 8 * blocks + 8) storage_.assign(fields * 8 * blocks + 8, 0);
    const auto at = reinterpret_cast<std::uintptr_t>(storage_.data());
    records_ = reinterpret_cast<double*>((at + 63) & ~std::uintptr_t{63});
    build_wide(n, d, records_);
}

void ContactRecords::gather(std::size_t c, const std::uint32_t* touching, const std::uint32_t* first,
                            const std::uint32_t* second, const double* xi, PairBatch& b) const {
    gather_wide(c, touching, first, second, records_, xi, b);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#else
bool ContactRecords::available() { return false; }
void ContactRecords::build(std::size_t, const DiskInputs&) {}
void ContactRecords::gather(std::size_t, const std::uint32_t*, const std::uint32_t*, const std::uint32_t*,
                            const double*, PairBatch&) const {}
#endif

}  // namespace vt
