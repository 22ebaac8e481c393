#include "dem/records.hpp"

#include "clones.hpp"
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

#define VT_AVX512 __attribute__((target("avx512f,avx512vl,popcnt")))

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

// Four vectors of eight doubles (x, y, px, py of eight disks or pairs) to
// four-double rows, the first half of each record, rows l and l + 4 in
// vector l (row l in its low half), and back: the same shuffles do both.
VT_AVX512 inline void transpose4(const __m512d* in, __m512d* out) {
    const __m512i lo = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0), hi = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
    const __m512d t0 = _mm512_unpacklo_pd(in[0], in[1]), t1 = _mm512_unpackhi_pd(in[0], in[1]);
    const __m512d t2 = _mm512_unpacklo_pd(in[2], in[3]), t3 = _mm512_unpackhi_pd(in[2], in[3]);
    out[0] = _mm512_permutex2var_pd(t0, lo, t2), out[2] = _mm512_permutex2var_pd(t0, hi, t2);
    out[1] = _mm512_permutex2var_pd(t1, lo, t3), out[3] = _mm512_permutex2var_pd(t1, hi, t3);
}

// Eight disks at a time: the arrays loaded (past n, zeros), the spins
// multiplied by the radii, transposed into eight records. Frictionless,
// the first half of each record only (x, y, px, py).
template <bool Friction>
VT_AVX512 void build_wide(std::size_t n, const DiskInputs& d, double* __restrict rec) {
    for (std::size_t k = 0; k < n; k += 8) {
        const __mmask8 in = n - k >= 8 ? 0xFF : static_cast<__mmask8>((1u << (n - k)) - 1);
        __m512d a[8] = {_mm512_maskz_loadu_pd(in, d.x + k), _mm512_maskz_loadu_pd(in, d.y + k),
                        _mm512_maskz_loadu_pd(in, d.px + k), _mm512_maskz_loadu_pd(in, d.py + k)};
        if constexpr (Friction) {
            const __m512d r = _mm512_maskz_loadu_pd(in, d.r + k);
            a[4] = _mm512_mul_pd(_mm512_maskz_loadu_pd(in, d.wp + k), r);
            a[5] = _mm512_maskz_loadu_pd(in, d.vx + k);
            a[6] = _mm512_maskz_loadu_pd(in, d.vy + k);
            a[7] = _mm512_mul_pd(_mm512_maskz_loadu_pd(in, d.w + k), r);
            transpose8(a);
            for (int l = 0; l < 8; ++l) _mm512_store_pd(rec + 8 * (k + l), a[l]);
        } else {
            __m512d rows[4];
            transpose4(a, rows);
            for (int l = 0; l < 4; ++l) {
                _mm256_store_pd(rec + 8 * (k + l), _mm512_castpd512_pd256(rows[l]));
                _mm256_store_pd(rec + 8 * (k + l + 4), _mm512_extractf64x4_pd(rows[l], 1));
            }
        }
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

// The eight inputs of the batch's contacts 0 .. c-1, whose disks are in
// b.i and b.j: eight contacts, transposed, are a block of the batch's
// arrays, stored whole and aligned; a last block of fewer is filled with
// zeros.
VT_AVX512 void contact_blocks(std::size_t c, const double* __restrict rec, PairBatch& b) {
    const __m512i flip = _mm512_set_epi64(0, INT64_MIN, INT64_MIN, 0, INT64_MIN, INT64_MIN, INT64_MIN, INT64_MIN);
    double* const out[8] = {b.dx, b.dy, b.dvxp, b.dvyp, b.spinp, b.dvxh, b.dvyh, b.spinh};
    for (std::size_t q = 0; q < c; q += 8) {  // whole blocks: the capacity is a multiple of 8
        const std::size_t here = c - q < 8 ? c - q : 8;
        __m512d a[8];
        for (std::size_t l = 0; l < 8; ++l) {
            a[l] = _mm512_setzero_pd();
            if (l < here) a[l] = contact_inputs(rec, b.i[q + l], b.j[q + l], flip);
        }
        transpose8(a);
        for (int f = 0; f < 8; ++f) _mm512_store_pd(out[f] + q, a[f]);
    }
}

// ContactRecords::gather(): the contacts' disks and springs through
// touching and the list, then their inputs.
VT_AVX512 void gather_wide(std::size_t c, const std::uint32_t* __restrict touching,
                           const std::uint32_t* __restrict first, const std::uint32_t* __restrict second,
                           const double* __restrict rec, const double* __restrict xi, PairBatch& b) {
    for (std::size_t q = 0; q < c; ++q) {
        const std::uint32_t p = touching[q];
        b.i[q] = first[p], b.j[q] = second[p], b.xi[q] = xi[p];
    }
    contact_blocks(c, rec, b);
}

// The lanes of a 128-bit vector into a 512-bit one at position L (AVX-512
// F: the double-precision insert is DQ's).
template <int L>
VT_AVX512 inline __m512d insert128(__m512d v, __m128d x) {
    return _mm512_castps_pd(_mm512_insertf32x4(_mm512_castpd_ps(v), _mm_castpd_ps(x), L));
}

// dx dx + dy dy of eight listed pairs (lanes past `here`, 0), from the
// records' (x, y): one 128-bit subtraction and multiplication a pair, then
// the two products of each pair added across lanes.
VT_AVX512 inline __m512d squared_separations(const double* __restrict rec, const std::uint32_t* __restrict i,
                                             const std::uint32_t* __restrict j, std::size_t here) {
    __m128d m[8];
    for (std::size_t l = 0; l < 8; ++l) {
        m[l] = _mm_setzero_pd();
        if (l < here) {
            const __m128d d = _mm_sub_pd(_mm_load_pd(rec + 8 * j[l]), _mm_load_pd(rec + 8 * i[l]));
            m[l] = _mm_mul_pd(d, d);
        }
    }
    const __m512d lo = insert128<3>(insert128<2>(insert128<1>(_mm512_castpd128_pd512(m[0]), m[1]), m[2]), m[3]);
    const __m512d hi = insert128<3>(insert128<2>(insert128<1>(_mm512_castpd128_pd512(m[4]), m[5]), m[6]), m[7]);
    const __m512i xs = _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0), ys = _mm512_set_epi64(15, 13, 11, 9, 7, 5, 3, 1);
    return _mm512_add_pd(_mm512_permutex2var_pd(lo, xs, hi), _mm512_permutex2var_pd(lo, ys, hi));
}

// The lanes of v in `keep`, packed, stored at `to` as a whole block.
VT_AVX512 inline void store_kept(std::uint32_t* to, __mmask8 keep, __m256i v) {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(to), _mm256_maskz_compress_epi32(keep, v));
}

// ContactRecords::touch() without friction, eight listed pairs at a time:
// x_j - x_i by one 256-bit subtraction a pair (the records' first half),
// pairs l and l + 4 in one vector for transpose4(), the touching lanes
// compressed into the batch with their disks.
VT_AVX512 std::size_t touch_frictionless(std::size_t& at, std::size_t pairs, const std::uint32_t* __restrict first,
                                         const std::uint32_t* __restrict second, const double* __restrict rec,
                                         double reach, PairBatch& b) {
    const __m512d reach2 = _mm512_set1_pd(reach * reach);
    double* const out[4] = {b.dx, b.dy, b.dvxp, b.dvyp};
    std::size_t c = 0, k = at;
    while (k < pairs && c + 8 <= PairBatch::capacity) {
        const std::size_t here = pairs - k < 8 ? pairs - k : 8;
        __m256d d[8];
        for (std::size_t l = 0; l < 8; ++l) {
            d[l] = _mm256_setzero_pd();
            if (l < here)
                d[l] = _mm256_sub_pd(_mm256_load_pd(rec + 8 * second[k + l]), _mm256_load_pd(rec + 8 * first[k + l]));
        }
        __m512d rows[4], a[4];
        for (int l = 0; l < 4; ++l) rows[l] = _mm512_insertf64x4(_mm512_castpd256_pd512(d[l]), d[l + 4], 1);
        transpose4(rows, a);
        const __mmask8 valid = static_cast<__mmask8>((1u << here) - 1);
        const __m512d d2 = _mm512_add_pd(_mm512_mul_pd(a[0], a[0]), _mm512_mul_pd(a[1], a[1]));
        const __mmask8 keep = _mm512_mask_cmp_pd_mask(valid, d2, reach2, _CMP_NGE_UQ);  // !(d2 >= reach^2)
        for (int f = 0; f < 4; ++f) _mm512_storeu_pd(out[f] + c, _mm512_maskz_compress_pd(keep, a[f]));
        store_kept(b.i + c, keep, _mm256_maskz_loadu_epi32(valid, first + k));
        store_kept(b.j + c, keep, _mm256_maskz_loadu_epi32(valid, second + k));
        c += static_cast<std::size_t>(__builtin_popcount(keep));
        k += here;
    }
    at = k;
    return c;
}

// ContactRecords::touch() with friction, in two passes. First the test,
// eight listed pairs at a time from the records' (x, y), compressing only
// the touching pairs' indices, disks and springs. Then the eight inputs of
// the contacts, two in five of the pairs listed (contact_blocks()).
// Compressing all eight inputs of every listed pair took a quarter more
// time: a compress is slow on AMD's cores (docs/performance.md, session 11).
VT_AVX512 std::size_t touch_friction(std::size_t& at, std::size_t pairs, const std::uint32_t* __restrict first,
                                     const std::uint32_t* __restrict second, const double* __restrict rec,
                                     double reach, double* __restrict xi, std::uint32_t* __restrict touching,
                                     PairBatch& b) {
    const __m512d reach2 = _mm512_set1_pd(reach * reach), zero = _mm512_setzero_pd();
    const __m256i lanes = _mm256_set_epi32(7, 6, 5, 4, 3, 2, 1, 0);
    std::size_t c = 0, k = at;
    while (k < pairs && c + 8 <= PairBatch::capacity) {
        const std::size_t here = pairs - k < 8 ? pairs - k : 8;
        const __mmask8 valid = static_cast<__mmask8>((1u << here) - 1);
        const __m512d d2 = squared_separations(rec, first + k, second + k, here);
        const __mmask8 keep = _mm512_mask_cmp_pd_mask(valid, d2, reach2, _CMP_NGE_UQ);  // !(d2 >= reach^2)
        store_kept(touching + c, keep, _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)), lanes));
        store_kept(b.i + c, keep, _mm256_maskz_loadu_epi32(valid, first + k));
        store_kept(b.j + c, keep, _mm256_maskz_loadu_epi32(valid, second + k));
        _mm512_storeu_pd(b.xi + c, _mm512_maskz_compress_pd(keep, _mm512_maskz_loadu_pd(valid, xi + k)));
        _mm512_mask_storeu_pd(xi + k, static_cast<__mmask8>(valid & ~keep), zero);  // contacts that ended
        c += static_cast<std::size_t>(__builtin_popcount(keep));
        k += here;
    }
    at = k;
    contact_blocks(c, rec, b);
    return c;
}

}  // namespace

bool ContactRecords::available() { return cpu_has_avx512_vl(); }

void ContactRecords::build(std::size_t n, const DiskInputs& d, bool friction) {
    // Whole blocks of eight records, 64-byte aligned.
    const std::size_t blocks = (n + 7) / 8;
    if (storage_.size() < fields * 8 * blocks + 8) storage_.assign(fields * 8 * blocks + 8, 0);
    const auto at = reinterpret_cast<std::uintptr_t>(storage_.data());
    records_ = reinterpret_cast<double*>((at + 63) & ~std::uintptr_t{63});
    if (friction) build_wide<true>(n, d, records_);
    else build_wide<false>(n, d, records_);
}

void ContactRecords::gather(std::size_t c, const std::uint32_t* touching, const std::uint32_t* first,
                            const std::uint32_t* second, const double* xi, PairBatch& b) const {
    gather_wide(c, touching, first, second, records_, xi, b);
}
std::size_t ContactRecords::touch(std::size_t& at, std::size_t pairs, const std::uint32_t* first,
                                  const std::uint32_t* second, double reach, bool friction, double* xi,
                                  std::uint32_t* touching, PairBatch& b) const {
    return friction ? touch_friction(at, pairs, first, second, records_, reach, xi, touching, b)
                    : touch_frictionless(at, pairs, first, second, records_, reach, b);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#else
bool ContactRecords::available() { return false; }
void ContactRecords::build(std::size_t, const DiskInputs&, bool) {}
void ContactRecords::gather(std::size_t, const std::uint32_t*, const std::uint32_t*, const std::uint32_t*,
                            const double*, PairBatch&) const {}
std::size_t ContactRecords::touch(std::size_t&, std::size_t, const std::uint32_t*, const std::uint32_t*, double, bool,
                                  double*, std::uint32_t*, PairBatch&) const {
    return 0;
}
#endif

}  // namespace vt
