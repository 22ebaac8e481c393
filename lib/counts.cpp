#include "counts.hpp"

#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "clones.hpp"
#include "errors.hpp"
#include "io.hpp"
#include "table.hpp"

namespace vt {

const std::vector<std::string>& counts_columns() {
    static const std::vector<std::string> c = {"block", "i",  "j",  "occupancy", "xp",
                                               "xm",    "yp", "ym", "diagonal",  "skipped"};
    return c;
}

// ---------------------------------------------------------------- the grid

static void check_size(long long nx, long long ny, const std::string& where) {
    if (!grid_size_ok(nx, ny))
        throw InputError(where + ": grid " + std::to_string(nx) + " x " + std::to_string(ny) + " out of range (1.." +
                         std::to_string(max_grid_side) + " cells per side, at most " + std::to_string(max_grid_cells) +
                         " cells)");
}

static void check_ell(double ell, const std::string& where) {
    if (!(ell > 0) || !std::isfinite(ell))
        throw InputError(where + ": cell size ell must be a finite number > 0, found " + format_double(ell));
}

static bool parse_frame(const std::string& s, const std::string& where) {
    if (s == "vessel") return true;
    if (s == "lab") return false;
    throw InputError(where + ": frame must be 'vessel' or 'lab', found '" + truncate_for_message(s) + "'");
}

std::string format_grid(const Grid& g) {
    return std::to_string(g.nx) + " " + std::to_string(g.ny) + " " + format_double(g.ell) + " " +
           g.frame_name();
}

Grid parse_grid(const std::string& value, const std::string& where) {
    std::istringstream in(value);
    std::string nx, ny, ell, frame, extra;
    if (!(in >> nx >> ny >> ell >> frame) || (in >> extra))
        throw InputError(where + ": grid expects 'NX NY ELL FRAME', found '" + truncate_for_message(value) + "'");
    Grid g;
    long long x = parse_int(nx, where + ": grid NX"), y = parse_int(ny, where + ": grid NY");
    check_size(x, y, where);
    g.nx = static_cast<int>(x);
    g.ny = static_cast<int>(y);
    g.ell = parse_double(ell, where + ": grid ELL");
    check_ell(g.ell, where);
    g.vessel_frame = parse_frame(frame, where + ": grid FRAME");
    return g;
}

Grid grid_of(const Header& h, const std::string& where) { return parse_grid(h.get("grid", where), where); }

Grid resolve_grid(const Header& h, const GridOptions& opt, const std::string& where) {
    auto from_header = [&](const std::string& key, const char* option) -> std::string {
        auto v = h.find("scene.cells." + key);
        if (!v)
            throw InputError(where + ": no grid: the trajectory header has no 'scene.cells." + key +
                             "' line and no " + option + " was given");
        return *v;
    };
    const std::string src = where + ": header key 'scene.cells.";
    Grid g;
    g.ell = opt.ell ? *opt.ell : parse_double(from_header("ell", "--ell"), src + "ell'");
    auto side = [&](const std::optional<int>& o, const char* key, const char* option) {
        if (o) return static_cast<long long>(*o);
        return parse_int(from_header(key, option), src + key + "'");
    };
    long long nx = side(opt.nx, "nx", "--nx"), ny = side(opt.ny, "ny", "--ny");
    check_size(nx, ny, where);
    check_ell(g.ell, where);
    g.nx = static_cast<int>(nx);
    g.ny = static_cast<int>(ny);
    g.vessel_frame = opt.frame ? parse_frame(*opt.frame, "--frame")
                               : parse_frame(from_header("frame", "--frame"), src + "frame'");
    return g;
}

// ---------------------------------------------------------------- counting

// Histogram bins: (di + 1) * 3 + (dj + 1) for |di|, |dj| <= 1, else bin 9.
static constexpr int bins = 10, bin_stay = 4, bin_skipped = 9;

CellCounter::CellCounter(const Grid& grid, long long block_frames, std::size_t first, std::size_t count,
                         int fields)
    : grid_(grid), block_frames_(block_frames), first_(first), count_(count), fields_(fields),
      ci_(count), cj_(count), cell_(count), slot_(count),
      hist_size_(static_cast<std::size_t>(grid.cells() + 1) * bins),
      hist_copies_(hist_size_ * sizeof(std::uint64_t) <= max_copied_histogram ? hist_copies : 1),
      hist_(hist_size_ * hist_copies_, 0) {
    if (block_frames < 1) throw InputError("block_frames must be >= 1");
    if (fields != 2 && fields != 4) throw std::logic_error("CellCounter: 2 or 4 fields per particle expected");
    reciprocal_ = grid.inverse_exact();
}

// The particle loops are also compiled for AVX2 and AVX-512, picked at load
// time where the CPU has them (clones.hpp; the baseline x86-64 build has
// SSE2 only): AVX2 made them about 1.4x faster, AVX-512 another 1.3x.

namespace {

// The state a frame updates, per particle: cell indices and linear cell
// (cells() when outside) of the previous frame, and the histogram slot of
// the pair that ends at this frame.
struct Particles {
    std::int32_t* __restrict ci;
    std::int32_t* __restrict cj;
    std::int32_t* __restrict cell;
    std::uint32_t* __restrict slot;
};

// The loop over particles, with the stride a compile-time constant and no
// aliasing so that the compiler vectorises it; only the histogram increments
// (a scatter) are left to a scalar loop. `Clamp` selects cell_coordinate for
// frames that hold absurdly large coordinates; `Reciprocal` multiplies by
// 1/ell, which is exact, and so equal to Grid's division, only when ell is a
// power of two (as the paper's ell = 1).
template <int Stride, bool Clamp, bool Reciprocal>
VT_VECTOR_CLONES void locate_particles(const float* __restrict p, std::size_t count, double ell, double y0,
                                       std::int32_t nx, std::int32_t ny, Particles s) {
    const std::int32_t outside = nx * ny;
    const double inv = 1 / ell;
    for (std::size_t k = 0; k < count; ++k) {
        // Same arithmetic as Grid::cell (h = y - y_bottom in double, then
        // / ell), so that cellify and probe agree on every boundary.
        const double x = p[k * Stride], h = p[k * Stride + 1] - y0;
        const double qx = Reciprocal ? x * inv : x / ell, qy = Reciprocal ? h * inv : h / ell;
        const std::int32_t i = Clamp ? cell_coordinate(qx) : floor_plus_one(qx);
        const std::int32_t j = Clamp ? cell_coordinate(qy) : floor_plus_one(qy);
        // Differences of clamped indices stay within int32; unsigned a, b <= 2
        // tests -1 <= d <= 1 in one comparison each.
        const std::uint32_t a = static_cast<std::uint32_t>(i - s.ci[k] + 1);
        const std::uint32_t b = static_cast<std::uint32_t>(j - s.cj[k] + 1);
        const std::uint32_t bin = ((a <= 2) & (b <= 2)) ? a * 3 + b : bin_skipped;
        s.slot[k] = static_cast<std::uint32_t>(s.cell[k]) * bins + bin;
        const bool in = (static_cast<std::uint32_t>(i - 1) < static_cast<std::uint32_t>(nx)) &
                        (static_cast<std::uint32_t>(j - 1) < static_cast<std::uint32_t>(ny));
        s.ci[k] = i;
        s.cj[k] = j;
        s.cell[k] = in ? (i - 1) + nx * (j - 1) : outside;
    }
}

using LocateFn = void (*)(const float*, std::size_t, double, double, std::int32_t, std::int32_t, Particles);

template <int Stride>
LocateFn pick_locate(bool clamp, bool reciprocal) {
    if (clamp) return reciprocal ? locate_particles<Stride, true, true> : locate_particles<Stride, true, false>;
    return reciprocal ? locate_particles<Stride, false, true> : locate_particles<Stride, false, false>;
}

// The largest |v| of n floats, from their bit patterns (integer operations
// vectorise where floating-point comparisons would not).
VT_VECTOR_CLONES float max_magnitude(const float* p, std::size_t n) {
    std::int32_t m = 0;  // signed: the masked patterns are >= 0, and signed compares are cheaper
    for (std::size_t k = 0; k < n; ++k) {
        std::int32_t b;
        std::memcpy(&b, p + k, sizeof b);
        b &= 0x7fffffff;
        m = b > m ? b : m;
    }
    float r;
    std::memcpy(&r, &m, sizeof r);
    return r;
}

}  // namespace

void CellCounter::add(const Frame& f) {
    const float* p = f.data.data() + first_ * fields_;
    const double y0 = grid_.vessel_frame ? f.y_bottom : 0.0;
    // Every |q| stays below (max |v| + |y0|) / ell (up to rounding): far
    // below 2^29 in any real stream, so the clamp is needed only rarely.
    const bool clamp = !((max_magnitude(p, count_ * fields_) + std::fabs(y0)) / grid_.ell < 1e8);
    const LocateFn locate = fields_ == 2 ? pick_locate<2>(clamp, reciprocal_) : pick_locate<4>(clamp, reciprocal_);
    locate(p, count_, grid_.ell, y0, grid_.nx, grid_.ny, {ci_.data(), cj_.data(), cell_.data(), slot_.data()});
    if (frames_++ == 0) return;  // no pair yet: the slots are meaningless

    const long long pair = frames_ - 2;
    if (pair % block_frames_ == 0) {
        if (blocks_ > 0) flush_block();
        ++blocks_;
    }
    // Alternate particles count into the histogram's copies in turn
    // (summed by histogram()). cellify of a 401 MB dem stream held in the
    // page cache then took 2.5 and 4.1 % less CPU time (CPU 1 and CPU 0,
    // 12 runs each alternating with one copy, docs/performance.md, session
    // 20); four copies did no better than two. Why cannot be measured
    // without counters; presumably an increment's load waits on earlier
    // stores that the CPU cannot yet tell apart from it, and the copies
    // halve how many those are.
    std::uint64_t* hist = hist_.data();
    std::size_t k = 0;
    if (hist_copies_ == hist_copies)
        for (; k + hist_copies <= count_; k += hist_copies)
            for (std::size_t c = 0; c < hist_copies; ++c) ++hist[c * hist_size_ + slot_[k + c]];
    for (; k < count_; ++k) ++hist[slot_[k]];
}

std::vector<std::uint64_t> CellCounter::histogram() const {
    std::vector<std::uint64_t> h(hist_.begin(), hist_.begin() + static_cast<std::ptrdiff_t>(hist_size_));
    for (std::size_t c = 1; c < hist_copies_; ++c)
        for (std::size_t b = 0; b < hist_size_; ++b) h[b] += hist_[c * hist_size_ + b];
    return h;
}

void CellCounter::flush_block() {
    const int cells = grid_.cells();
    const std::vector<std::uint64_t> all = histogram();
    for (int c = 0; c < cells; ++c) {
        const std::uint64_t* h = all.data() + static_cast<std::size_t>(c) * bins;
        CellCounts k;
        for (int b = 0; b < bins; ++b) k.occupancy += h[b];
        k.xm = h[0] + h[1] + h[2];  // di = -1
        k.xp = h[6] + h[7] + h[8];  // di = +1
        k.ym = h[0] + h[3] + h[6];  // dj = -1
        k.yp = h[2] + h[5] + h[8];  // dj = +1
        k.diagonal = h[0] + h[2] + h[6] + h[8];
        k.skipped = h[bin_skipped];
        moves_ += k.occupancy - h[bin_stay];
        skipped_ += k.skipped;
        out_.push_back(k);
    }
    std::fill(hist_.begin(), hist_.end(), 0);
}

std::vector<CellCounts> CellCounter::finish() {
    if (blocks_ > 0) flush_block();
    return std::move(out_);
}

std::string CountSummary::warning() const {
    if (moves == 0 || static_cast<double>(skipped) <= 1e-4 * static_cast<double>(moves)) return "";
    return "warning: " + std::to_string(skipped) + " of " + std::to_string(moves) + " moves (" +
           format_double(100.0 * static_cast<double>(skipped) / static_cast<double>(moves)) +
           "%) jumped more than one cell between frames and were skipped: the sampling interval is "
           "too long for this cell size";
}

// Particles [first, first + count) of the selected species.
static std::pair<std::size_t, std::size_t> species_range(const TrajectoryMeta& meta, const std::string& name,
                                                         const std::string& where) {
    if (name.empty()) return {0, static_cast<std::size_t>(meta.particles)};
    if (meta.species.empty())
        throw InputError(where + ": --species " + name + " given, but the stream has no 'species' lines");
    std::size_t first = 0;
    std::vector<std::string> names;
    for (const auto& s : meta.species) {
        if (s.name == name) return {first, static_cast<std::size_t>(s.count)};
        first += static_cast<std::size_t>(s.count);
        names.push_back(s.name);
    }
    throw InputError(where + ": no species '" + name + "' in the stream (it has: " + join(names, ", ") + ")");
}

CountPlan plan_counts(const TrajectoryMeta& meta, const std::string& name, const CountOptions& opt) {
    CountPlan out;
    out.grid = resolve_grid(meta.header, opt.grid, name);
    if (opt.block_frames > 0) {
        out.block_frames = opt.block_frames;
    } else {
        if (opt.blocks < 1) throw InputError("--blocks must be >= 1, found " + std::to_string(opt.blocks));
        if (meta.frames < 2)
            throw InputError(name + ": the header announces " + std::to_string(meta.frames) +
                             " frames; counting needs at least 2 (one frame pair)");
        // Layout from the announced frames, so a truncated stream keeps the
        // block boundaries of the complete one.
        out.block_frames = (meta.frames - 1 + opt.blocks - 1) / opt.blocks;
    }
    // The table the announced frames would fill, refused before counting.
    const long long pairs = std::max(meta.frames - 1, 0LL);
    const long long blocks = pairs / out.block_frames + (pairs % out.block_frames != 0);
    if (blocks > max_count_rows / out.grid.cells())
        throw InputError(name + ": " + std::to_string(meta.frames) + " frames in blocks of " +
                         std::to_string(out.block_frames) + " frame pairs on " + std::to_string(out.grid.cells()) +
                         " cells make more than " + std::to_string(max_count_rows) +
                         " rows (blocks x cells): give fewer --blocks, a larger --block-frames or a coarser grid");
    std::tie(out.first, out.count) = species_range(meta, opt.species, name);
    return out;
}

Counts finish_counts(const TrajectoryReader& reader, const std::string& name, const CountOptions& opt,
                     const CountPlan& plan, CellCounter& counter, CountSummary& summary) {
    if (counter.frames() < 2)
        throw InputError(name + ": " + std::to_string(counter.frames()) +
                         " complete frame(s); counting needs at least 2 (one frame pair)");
    Counts out;
    out.source = name;
    out.grid = plan.grid;
    out.block_frames = plan.block_frames;
    out.cells = counter.finish();
    out.blocks = counter.blocks();

    summary.frames = counter.frames();
    summary.particle_frames = (counter.frames() - 1) * static_cast<long long>(plan.count);
    summary.moves = counter.moves();
    summary.skipped = counter.skipped();
    summary.truncated = reader.truncated();

    out.header = reader.meta().header;
    out.header.add("grid", format_grid(out.grid));
    out.header.add("blocks", std::to_string(out.blocks));
    out.header.add("block_frames", std::to_string(out.block_frames));
    out.header.add("species_filter", opt.species.empty() ? "all" : opt.species);
    out.header.add("frames_read", std::to_string(counter.frames()));
    out.header.add("truncated", reader.truncated() ? "yes" : "no");
    return out;
}

Counts count_trajectory(TrajectoryReader& reader, const std::string& name, const CountOptions& opt,
                        CountSummary& summary) {
    const CountPlan plan = plan_counts(reader.meta(), name, opt);
    CellCounter counter(plan.grid, plan.block_frames, plan.first, plan.count, reader.meta().fields());
    Frame frame;
    while (reader.next(frame)) counter.add(frame);
    return finish_counts(reader, name, opt, plan, counter, summary);
}

// ---------------------------------------------------------------- the table

void write_counts(std::FILE* out, const Counts& k) {
    TableWriter w(out, "counts", 1, k.header, counts_columns());
    const int cells = k.grid.cells();
    for (int b = 0; b < k.blocks; ++b)
        for (int c = 0; c < cells; ++c) {
            const CellCounts& n = k.at(b, c);
            w.cell(static_cast<long long>(b));
            w.cell(static_cast<long long>(c % k.grid.nx + 1));
            w.cell(static_cast<long long>(c / k.grid.nx + 1));
            for (std::uint64_t v : {n.occupancy, n.xp, n.xm, n.yp, n.ym, n.diagonal, n.skipped})
                w.cell(static_cast<long long>(v));
            w.end_row();
        }
}

Counts read_counts(const std::string& path) {
    Table t = read_table_file(path, "counts", counts_columns());
    Counts k;
    k.source = t.source;
    k.header = t.header;
    k.grid = grid_of(t.header, t.source);
    const long long blocks = t.header.get_int("blocks", t.source);
    k.block_frames = t.header.get_int("block_frames", t.source);
    if (k.block_frames < 1) throw InputError(t.source + ": header key 'block_frames' must be >= 1");
    const long long cells = k.grid.cells();
    if (blocks < 1 || blocks > max_count_rows / cells)
        throw InputError(t.source + ": header key 'blocks': expected 1.." + std::to_string(max_count_rows / cells) +
                         " for the " + std::to_string(cells) + " cells of the grid (at most " +
                         std::to_string(max_count_rows) + " rows), found " + std::to_string(blocks));
    if (static_cast<long long>(t.rows.size()) != blocks * cells)
        throw InputError(t.source + ": expected one row per block and cell (" + std::to_string(blocks) +
                         " blocks x " + std::to_string(cells) + " cells), found " +
                         std::to_string(t.rows.size()) + " rows");
    k.blocks = static_cast<int>(blocks);
    k.cells.assign(t.rows.size(), CellCounts{});
    std::vector<char> seen(t.rows.size(), 0);
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
        const std::string where = t.source + ":" + std::to_string(t.line_of(r));
        long long v[10];
        for (std::size_t c = 0; c < 10; ++c) {
            v[c] = t.integer(r, c);
            if (v[c] < 0) throw InputError(where + ": column " + t.columns[c] + " is negative");
            if (c >= 3 && static_cast<std::uint64_t>(v[c]) > max_count)
                throw InputError(where + ": column " + t.columns[c] + ": " + std::to_string(v[c]) +
                                 " is more than 2^53, the largest count einstein sums exactly");
        }
        const long long b = v[0], i = v[1], j = v[2];
        if (b >= blocks || !k.grid.inside(i, j))
            throw InputError(where + ": block " + std::to_string(b) + " cell (" + std::to_string(i) + "," +
                             std::to_string(j) + ") outside 0.." + std::to_string(blocks - 1) + " x the " +
                             std::to_string(k.grid.nx) + " x " + std::to_string(k.grid.ny) + " grid");
        const std::size_t idx = static_cast<std::size_t>(b * cells + k.grid.index(i, j));
        if (seen[idx]) throw InputError(where + ": block " + std::to_string(b) + " cell (" + std::to_string(i) +
                                        "," + std::to_string(j) + ") given twice");
        seen[idx] = 1;
        CellCounts& n = k.cells[idx];
        n.occupancy = v[3], n.xp = v[4], n.xm = v[5], n.yp = v[6], n.ym = v[7], n.diagonal = v[8],
        n.skipped = v[9];
        // Each counted particle-pair adds at most one of xp/xm, one of yp/ym,
        // or one skipped; a diagonal move is one x and one y move.
        if (n.xp + n.xm + n.skipped > n.occupancy || n.yp + n.ym + n.skipped > n.occupancy ||
            n.diagonal > n.xp + n.xm || n.diagonal > n.yp + n.ym)
            throw InputError(where + ": inconsistent counts (xp + xm + skipped and yp + ym + skipped must "
                                     "not exceed occupancy, diagonal not exceed the x or the y moves)");
    }
    return k;
}

}  // namespace vt
