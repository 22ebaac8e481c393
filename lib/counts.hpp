#pragma once
// The counts table (cellify -> einstein), SPEC section 5 and
// docs/formats/counts.md: the counting rule, its streaming counter, and the
// table's reader and writer.
//
// For every pair of consecutive frames (n, n+1) and every selected particle
// whose cell c at frame n is inside the grid: occupancy[c] += 1; with di, dj
// the change of its (unclamped) cell indices, di = +-1 -> xp/xm, dj = +-1 ->
// yp/ym, both nonzero -> also diagonal; |di| > 1 or |dj| > 1 -> skipped only.
// The pair belongs to block floor(n / block_frames) (n and blocks 0-based).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "grid.hpp"
#include "header.hpp"
#include "trajectory.hpp"

namespace vt {

class CheckpointWriter;
class CheckpointReader;

// Transition counts of one cell over one block of frame pairs.
struct CellCounts {
    std::uint64_t occupancy = 0, xp = 0, xm = 0, yp = 0, ym = 0, diagonal = 0, skipped = 0;
};

// A counts table in memory.
struct Counts {
    Header header;  // every '#' line after the magic line: source header, counts keys, provenance
    Grid grid;
    long long block_frames = 1;
    int blocks = 0;
    std::vector<CellCounts> cells;  // blocks * grid.cells(), block-major, then Grid::index
    std::string source;             // file name, for messages

    const CellCounts& at(int block, int cell) const {
        return cells[static_cast<std::size_t>(block) * grid.cells() + cell];
    }
};

const std::vector<std::string>& counts_columns();

// Bounds of a counts table, so that neither a hostile file nor a hostile
// trajectory header can ask for an absurd table or overflow a sum: a count
// is at most 2^53 (einstein sums counts in double, exact up to there), and a
// table has at most max_count_rows rows (blocks x cells).
inline constexpr std::uint64_t max_count = std::uint64_t{1} << 53;
inline constexpr long long max_count_rows = 10'000'000;

// The grid as one header value "NX NY ELL FRAME" (key "grid"), and back.
std::string format_grid(const Grid& g);
Grid parse_grid(const std::string& value, const std::string& where);
// The grid of a counts, flow or temps header (key "grid"); InputError naming `where`.
Grid grid_of(const Header& h, const std::string& where);

// Grid overrides given on the command line; unset ones come from the
// trajectory header's scene.cells.* keys.
struct GridOptions {
    std::optional<double> ell;
    std::optional<int> nx, ny;
    std::optional<std::string> frame;  // "vessel" or "lab"
};
// Refuses (InputError naming `where` and the missing key) a grid that
// neither the header nor the options define, and nonsensical values.
Grid resolve_grid(const Header& trajectory_header, const GridOptions& opt, const std::string& where);

// Counts frames as they stream by; no allocation per frame. Per particle,
// the cell of the previous frame is kept; one vectorised pass over a new
// frame computes the new cells and each pair's histogram slot (cell x the ten
// move kinds: 9 of (di,dj) in {-1,0,1}^2, plus skipped), a second pass adds
// one to each slot, and the histogram is folded into the CellCounts columns
// when a block ends.
class CellCounter {
public:
    // Counts particles [first, first + count) of frames holding `fields`
    // floats per particle (x y first).
    CellCounter(const Grid& grid, long long block_frames, std::size_t first, std::size_t count, int fields);
    void add(const Frame& f);
    // Closes the last block; the counts are then complete. Call once.
    std::vector<CellCounts> finish();
    long long frames() const { return frames_; }
    int blocks() const { return blocks_; }
    // Moves that changed cell (including skipped ones) and skipped moves,
    // over every counted pair: the sampling-interval check.
    std::uint64_t moves() const { return moves_; }
    std::uint64_t skipped() const { return skipped_; }
    // The counts so far (finished blocks, the histogram of the current one,
    // the cells of the last frame), to a checkpoint and back
    // (counts_checkpoint.cpp); restore() into a counter built alike.
    void save(CheckpointWriter& w) const;
    void restore(const CheckpointReader& r);

private:
    void flush_block();
    std::vector<std::uint64_t> histogram() const;  // the copies summed

    Grid grid_;
    long long block_frames_;
    std::size_t first_, count_;
    int fields_;
    bool reciprocal_;  // grid_.inverse_exact(): x * (1/ell) == x / ell, once per counter
    long long frames_ = 0;
    int blocks_ = 0;
    std::uint64_t moves_ = 0, skipped_ = 0;
    // Per particle: the cell indices and linear cell of the last frame, and
    // the histogram slot (cell * 10 + move kind) of the last pair.
    std::vector<std::int32_t> ci_, cj_, cell_;
    std::vector<std::uint32_t> slot_;
    // The histogram of the block in progress: (cells + 1) x 10 counters, the
    // last cell collecting outside starts, in hist_copies_ copies that
    // add() counts into in turn and histogram() sums (counts.cpp, add()):
    // two where one takes at most 16 KiB (the paper's grid: 11.5 kB), so
    // that both stay in L1, one for larger grids.
    static constexpr std::size_t hist_copies = 2;
    static constexpr std::size_t max_copied_histogram = 16 << 10;  // bytes of one histogram
    std::size_t hist_size_, hist_copies_;
    std::vector<std::uint64_t> hist_;
    std::vector<CellCounts> out_;
};

// floor(q) + 1 for |q| < 2^30, without floating-point comparisons (which
// keep compilers from vectorising loops under the default trapping-math
// rules): truncate, then subtract 1 when the exact remainder q - trunc(q) is
// negative (its sign bit; + 0.0 turns a -0 remainder into +0).
inline std::int32_t floor_plus_one(double q) {
    const std::int32_t t = static_cast<std::int32_t>(q);
    const double rest = (q - static_cast<double>(t)) + 0.0;
    std::uint64_t bits;
    std::memcpy(&bits, &rest, sizeof bits);
    return t - static_cast<std::int32_t>(bits >> 63) + 1;
}

// The 1-based cell index floor(q) + 1 of q = coordinate / ell, exactly as
// Grid::cell computes it, for any finite q: clamped to +-2^29 first so that
// absurd coordinates stay far outside the grid without integer overflow.
inline std::int32_t cell_coordinate(double q) {
    constexpr double lim = 536870912.0;  // 2^29
    return floor_plus_one(std::min(std::max(q, -lim), lim));
}

struct CountOptions {
    GridOptions grid;
    int blocks = 32;             // used when block_frames == 0
    long long block_frames = 0;  // 0: ceil((frames - 1) / blocks) from the announced frames
    std::string species;         // empty: every particle
};

// What cellify reports on stderr besides the table.
struct CountSummary {
    long long frames = 0, particle_frames = 0;  // pairs x selected particles
    std::uint64_t moves = 0, skipped = 0;
    bool truncated = false;
    long long resumed_frames = 0;  // of the frames, those an earlier process counted (--resume)
    // A warning when skipped moves exceed 1e-4 of the moves, else "".
    std::string warning() const;
};

// Reads the whole stream and counts it. The header of the result is the
// stream's header carried over, then grid, blocks, block_frames,
// species_filter, frames_read, truncated; the caller adds provenance.
// `name` names the stream in messages.
Counts count_trajectory(TrajectoryReader& reader, const std::string& name, const CountOptions& opt,
                        CountSummary& summary);

// The parts of count_trajectory before and after its loop over frames:
// what the stream's header and the options make of the count (grid, block
// layout, selected particles), and the table of the finished counter.
struct CountPlan {
    Grid grid;
    long long block_frames = 1;
    std::size_t first = 0, count = 0;  // the selected particles
};
CountPlan plan_counts(const TrajectoryMeta& meta, const std::string& name, const CountOptions& opt);
Counts finish_counts(const TrajectoryReader& reader, const std::string& name, const CountOptions& opt,
                     const CountPlan& plan, CellCounter& counter, CountSummary& summary);

// cellify --checkpoint / --resume (docs/formats/checkpoint.md).
struct CountCheckpoints {
    std::string path;    // write checkpoints to this file ("": none)
    double every = 0;    // stream time between periodic checkpoints (0: none)
    std::string resume;  // continue this checkpoint ("": none); the input is then the stream after its offset
};
// count_trajectory of `in` with checkpoints: periodic ones at the frames of
// CheckpointSchedule(every, sample_dt), the frames dem checkpoints; and a
// last one when the stream ends short of its announced frames (its upstream
// was stopped), or when SIGINT or SIGTERM stops the count of a regular file.
// Returns the table, or nullopt once that last checkpoint is written.
std::optional<Counts> count_checkpointed(std::FILE* in, const std::string& name, const CountOptions& opt,
                                         bool allow_truncated, const CountCheckpoints& ck, CountSummary& summary);

void write_counts(std::FILE* out, const Counts& counts);
// Reads and validates a counts table ("-" = standard input): the grid and
// block keys, one row per block and cell, nonnegative and consistent counts.
Counts read_counts(const std::string& path);

}  // namespace vt
