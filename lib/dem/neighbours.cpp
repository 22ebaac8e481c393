#include "dem/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "clones.hpp"

namespace vt {

void Neighbours::configure(std::size_t n, double cutoff, double max_skin, double width, bool history) {
    n_ = n;
    cutoff_ = cutoff;
    max_skin_ = max_skin;
    width_ = width;
    columns_ = std::max(1, static_cast<int>(std::floor(width / (cutoff + 2 * max_skin))));
    history_ = history;
    wide_window_ = wide_sweep_window();
    wide_carry_ = wide_spring_carry();
    use_all_pairs(true);
    built_ = false;  // builds_ goes on: it counts over the list's life
    x0_.assign(n, 0);
    y0_.assign(n, 0);
    skin_.assign(n, 0);
    trigger2_.assign(n, 0);
    order_.resize(n);
    for (std::size_t k = 0; k < n; ++k) order_[k] = static_cast<std::uint32_t>(k);
    column_of_.assign(n, 0);
    column_start_.assign(columns_ + 1, 0);
    counts_.assign(2 * (n + 1), 0);
    // A disk has at most ~6 near neighbours at contact; reserve for a
    // generous skin so that the step loop does not allocate.
    // The sorted positions, each column followed by a sentinel (y = +inf)
    // that ends every sweep of it without a bounds check.
    // And 8 entries more, which the wide window (sweep.hpp) and the start
    // of the window against the next column (add_pairs) may read.
    xs_.assign(n + columns_ + 8, 0);
    ys_.assign(n + columns_ + 8, 0);
    hs_.assign(n + columns_ + 8, 0);
    ids_.assign(n + columns_ + 8, 0);
    for (auto* v : {&first_, &second_, &sorted_first_, &sorted_second_}) {
        v->clear();
        v->reserve(12 * n);
    }
    // The build by every pair (use_all_pairs) may keep all n (n - 1) / 2 pairs.
    swept_first_.assign(std::max(12 * n, n <= max_all_pairs ? all_pairs_room(n) : 0), 0);
    swept_second_.assign(swept_first_.size(), 0);
    xi_.clear();
    if (history_) {
        xi_.reserve(12 * n);
        old_first_.reserve(12 * n);
        old_second_.reserve(12 * n);
        old_xi_.reserve(12 * n);
        carry_scratch_.assign(12 * n + 8, 0);
    }
}

namespace {

// Whether some disk k moved more than sqrt(limit2[k]) relative to the frame
// risen by frame_dy. Restrict parameters so that it needs no alias check.
bool some_moved(std::size_t n, const double* __restrict x, const double* __restrict y,
                const double* __restrict x0, const double* __restrict y0, const double* __restrict limit2,
                double frame_dy) {
    std::uint64_t moved = 0;
    for (std::size_t k = 0; k < n; ++k)
        moved |= Neighbours::displaced(x[k], x0[k], y[k], y0[k], frame_dy, limit2[k]);
    return moved != 0;
}

// Whether some coordinate is not finite: x - x is 0 for a finite x and NaN
// otherwise, so one OR over the disks answers for them all. Cloned, as the
// engine's sweeps, which GCC vectorises for AVX2 and AVX-512 (for SSE2 it
// left it scalar).
VT_CLONES bool some_non_finite(std::size_t n, const double* __restrict x, const double* __restrict y) {
    std::uint64_t bad = 0;
    for (std::size_t k = 0; k < n; ++k) bad |= std::uint64_t{!((x[k] - x[k]) + (y[k] - y[k]) == 0)};
    return bad != 0;
}

// The first disk with a non-finite coordinate, or all_finite; only a bed
// that has blown up is looked at disk by disk.
std::size_t first_non_finite(std::size_t n, const double* __restrict x, const double* __restrict y) {
    if (!some_non_finite(n, x, y)) return Neighbours::all_finite;
    for (std::size_t k = 0; k < n; ++k)
        if (!std::isfinite(x[k]) || !std::isfinite(y[k])) return k;
    return Neighbours::all_finite;
}

// The skins of a build in [0, max_skin], which the columns were made wide
// enough for (a NaN, and -0, become +0: a skin out of range would lose
// pairs), and their squares; returns the widest. Cloned and of restrict
// parameters, so that it vectorises (through the members it stayed
// scalar); the widest by the skins' bits, which for doubles >= +0 order as
// the values do, since a maximum of doubles GCC vectorises only if it may
// ignore NaNs and the sign of zero.
VT_CLONES double clamp_skins(std::size_t n, const double* __restrict skin, double max_skin, double* __restrict out,
                             double* __restrict out2) {
    std::uint64_t widest = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const double s = skin[k] > 0 ? skin[k] : 0;
        const double c = s < max_skin ? s : max_skin;
        out[k] = c;
        out2[k] = c * c;
        std::uint64_t bits;
        std::memcpy(&bits, &c, sizeof c);
        widest = bits > widest ? bits : widest;
    }
    double w;
    std::memcpy(&w, &widest, sizeof w);
    return w;
}

}  // namespace

bool Neighbours::use_all_pairs(bool on) {
    all_pairs_ = on && n_ <= max_all_pairs ? wide_all_pairs() : nullptr;
    return all_pairs_ != nullptr;
}

std::size_t Neighbours::update(const double* x, const double* y, const double* skin, double frame_dy) {
    return !built_ || some_moved(n_, x, y, x0_.data(), y0_.data(), trigger2_.data(), frame_dy) ? build(x, y, skin)
                                                                                                    : all_finite;
}

void Neighbours::sort_into_columns(const double* x, const double* y) {
    // floor(x / cw) clamped to the columns: clamping first and truncating
    // gives the same column (truncation differs from floor only below 0,
    // where both clamp to 0) without a call to floor, which x86-64 has no
    // instruction for before SSE4.1.
    const double cw = width_ / columns_, last = columns_ - 1;
    for (std::size_t k = 0; k < n_; ++k) column_of_[k] = static_cast<int>(std::clamp(x[k] / cw, 0.0, last));
    auto less = [&](std::uint32_t a, std::uint32_t b) {
        return column_of_[a] != column_of_[b] ? column_of_[a] < column_of_[b] : y[a] < y[b];
    };
    // Insertion sort: the previous order is nearly right.
    for (std::size_t p = 1; p < n_; ++p) {
        std::uint32_t v = order_[p];
        std::size_t q = p;
        while (q > 0 && less(v, order_[q - 1])) {
            order_[q] = order_[q - 1];
            --q;
        }
        order_[q] = v;
    }
    std::fill(column_start_.begin(), column_start_.end(), 0);
    for (std::size_t k = 0; k < n_; ++k) ++column_start_[column_of_[k] + 1];
    for (int c = 0; c < columns_; ++c) column_start_[c + 1] += column_start_[c];
}

template <class Window>
void Neighbours::add_pairs(std::size_t a0, std::size_t a1, std::size_t b0, std::size_t b1, bool same, double widest,
                           Window window) {
    // Locals, not members: the stores of the pairs might alias the members,
    // and through `this` every candidate reloaded every array's address.
    const SweepColumns c{xs_.data(), ys_.data(), hs_.data(), ids_.data()};
    const double* __restrict ys = c.ys;
    // A pair is listed when closer than the sum of its half reaches; the
    // window above a disk reaches its own half reach plus the widest. Below
    // it, in the right column, the start of the window only moves up as the
    // disks do (lo): it is placed at twice the widest, further than any
    // pair's reach.
    //
    // The start moves up eight candidates at a time, by the run of those
    // below it: usually none or one, so that the loop's exit rarely
    // mispredicts, where one candidate at a time it did at every disk
    // (6 % of a build, docs/performance.md, session 11). The sentinel ends
    // the run; the lanes past it, the next column's or the padding, are
    // read but not counted.
    std::size_t lo = b0, m = swept_;
    for (std::size_t a = a0; a < a1; ++a) {
        const double yi = ys[a], hi = c.hs[a];
        if (!same)
            for (const double below = yi - 2 * widest;;) {
                unsigned run = 0;
                for (unsigned l = 0; l < 8; ++l) run |= unsigned{ys[lo + l] < below} << l;
                const unsigned step = static_cast<unsigned>(__builtin_ctz(~run));  // the leading lanes below
                lo += step;
                if (step < 8) break;
            }
        const std::size_t b = same ? a + 1 : lo;
        // Room for every candidate and a block (sweep.hpp), so that the
        // window need not check. The pair goes in as found; sort_pairs
        // orders its two disks, for the candidates kept only.
        if (const std::size_t room = m + (b1 - b) + 8; swept_first_.size() < room) {
            swept_first_.resize(2 * room);
            swept_second_.resize(2 * room);
        }
        m = window(c, b, c.xs[a], yi, hi, yi + hi + widest, c.ids[a], swept_first_.data(), swept_second_.data(), m);
    }
    swept_ = m;
}

void Neighbours::sort_pairs() {
    // Each pair as (lower, higher) index, then the canonical (first, second)
    // order by two stable counting sorts, by second then by first: O(N +
    // pairs) and no data-dependent branch. Both histograms are counted in
    // the one pass that orders the pairs' disks.
    const std::size_t m = swept_;
    const std::size_t n = n_;
    // Locals: see add_pairs.
    std::uint32_t* __restrict sf = swept_first_.data();
    std::uint32_t* __restrict ss = swept_second_.data();
    std::uint32_t* __restrict start_first = counts_.data();
    std::uint32_t* __restrict start_second = start_first + n + 1;
    std::fill(start_first, start_first + 2 * (n + 1), 0);
    for (std::size_t p = 0; p < m; ++p) {
        const std::uint32_t i = sf[p], j = ss[p];
        const std::uint32_t lo = i ^ ((i ^ j) & -std::uint32_t{j < i});  // min and max without a branch
        const std::uint32_t hi = lo ^ i ^ j;
        sf[p] = lo;
        ss[p] = hi;
        ++start_first[lo + 1];
        ++start_second[hi + 1];
    }
    for (std::size_t k = 0; k < n; ++k) {
        start_first[k + 1] += start_first[k];
        start_second[k + 1] += start_second[k];
    }
    auto scatter = [m](std::uint32_t* __restrict start, const std::uint32_t* __restrict key,
                       const std::uint32_t* __restrict other, std::uint32_t* __restrict key_out,
                       std::uint32_t* __restrict other_out) {
        for (std::size_t p = 0; p < m; ++p) {
            const std::uint32_t slot = start[key[p]]++;
            key_out[slot] = key[p];
            other_out[slot] = other[p];
        }
    };
    sorted_second_.resize(m);
    sorted_first_.resize(m);
    scatter(start_second, ss, sf, sorted_second_.data(), sorted_first_.data());
    first_.resize(m);
    second_.resize(m);
    scatter(start_first, sorted_first_.data(), sorted_second_.data(), first_.data(), second_.data());
}

void Neighbours::carry_history() {
    // Right after sort_pairs(), whose counts of the pairs by first disk now
    // end each disk's run.
    const std::size_t m = first_.size(), old = old_first_.size();
    // Zeroed by a fill of a constant +0, which GCC makes a memset: assign()
    // took its value by reference and stored it 16 bytes at a time.
    xi_.resize(m);
    std::fill(xi_.begin(), xi_.end(), 0.0);
    const SpringLists l{first_.data(), second_.data(), counts_.data(), m,
                        old_first_.data(), old_second_.data(), old_xi_.data(), old};
    if (wide_carry_) {
        if (carry_scratch_.size() < old + 8) carry_scratch_.resize(2 * old + 8);
        wide_carry_(l, carry_scratch_.data(), xi_.data());
    } else {
        carry_springs_walk(l, xi_.data());
    }
}

std::size_t Neighbours::build(const double* x, const double* y, const double* skin) {
    if (const std::size_t bad = first_non_finite(n_, x, y); bad != all_finite) return bad;
    ++builds_;
    built_ = true;
    if (history_) {
        first_.swap(old_first_);
        second_.swap(old_second_);
        xi_.swap(old_xi_);
    }
    swept_ = 0;
    const double widest = clamp_skins(n_, skin, max_skin_, skin_.data(), trigger2_.data()) + cutoff_ / 2;
    if (all_pairs_) {
        // The positions and half reaches in index order, in the columns'
        // arrays, which have room for the blocks' padding (all_pairs.hpp):
        // NaN half reaches there, since the columns leave their own values.
        std::copy(x, x + n_, xs_.begin());
        std::copy(y, y + n_, ys_.begin());
        for (std::size_t k = 0; k < n_; ++k) hs_[k] = cutoff_ / 2 + skin_[k];
        std::fill_n(hs_.begin() + static_cast<std::ptrdiff_t>(n_), 8, NAN);
        // The pairs by first disk end each disk's run in counts_, as after sort_pairs().
        const std::size_t m = all_pairs_(xs_.data(), ys_.data(), hs_.data(), n_, swept_first_.data(),
                                         swept_second_.data(), counts_.data());
        first_.assign(swept_first_.begin(), swept_first_.begin() + static_cast<std::ptrdiff_t>(m));
        second_.assign(swept_second_.begin(), swept_second_.begin() + static_cast<std::ptrdiff_t>(m));
    } else {
        by_columns(x, y, widest);
    }
    if (history_) carry_history();
    std::copy(x, x + n_, x0_.begin());
    std::copy(y, y + n_, y0_.begin());
    return all_finite;
}

void Neighbours::by_columns(const double* x, const double* y, double widest) {
    sort_into_columns(x, y);
    // Column c at slots column_start_[c] + c on, its sentinel after it.
    for (int c = 0; c < columns_; ++c) {
        for (std::size_t a = column_start_[c]; a < column_start_[c + 1]; ++a) {
            const std::uint32_t k = order_[a];
            xs_[a + c] = x[k];
            ys_[a + c] = y[k];
            hs_[a + c] = cutoff_ / 2 + skin_[k];
            ids_[a + c] = k;
        }
        ys_[column_start_[c + 1] + c] = INFINITY;
    }
    auto sweep = [&](auto window) {
        auto slot = [&](int c) { return column_start_[c] + c; };
        for (int c = 0; c < columns_; ++c) {
            const std::size_t end = column_start_[c + 1] + c;
            add_pairs(slot(c), end, slot(c), end, true, widest, window);
            if (c + 1 < columns_)
                add_pairs(slot(c), end, slot(c + 1), column_start_[c + 2] + c + 1, false, widest, window);
        }
    };
    // One at a time through a lambda, which is inlined (through a pointer,
    // as the wide window is, it would be a call per disk).
    if (wide_window_) sweep(wide_window_);
    else sweep([](const auto&... args) { return sweep_window(args...); });
    sort_pairs();
}

}  // namespace vt
