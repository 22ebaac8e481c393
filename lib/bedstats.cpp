#include "bedstats.hpp"

#include <cmath>

#include "errors.hpp"
#include "table.hpp"

namespace vt {

namespace {

// Columns x blocks accumulators (16 bytes each): a bound, so that a hostile
// width cannot ask for an absurd allocation.
constexpr long long max_column_blocks = 10'000'000;

// Sums of a quantity and of its weight per block, for a ratio of sums.
struct Blocked {
    std::vector<double> sum, weight;
    explicit Blocked(int blocks) : sum(blocks, 0), weight(blocks, 0) {}
    void add(int b, double v, double w = 1) {
        sum[b] += v;
        weight[b] += w;
    }
    // Mean of the block means (blocks of equal length) with its standard error.
    Estimate estimate() const {
        std::vector<double> means;
        for (std::size_t b = 0; b < sum.size(); ++b)
            if (weight[b] > 0) means.push_back(sum[b] / weight[b]);
        Estimate e;
        if (means.empty()) return {std::nan(""), std::nan("")};
        for (double m : means) e.mean += m;
        e.mean /= static_cast<double>(means.size());
        if (means.size() < 2) return {e.mean, std::nan("")};
        double var = 0;
        for (double m : means) var += (m - e.mean) * (m - e.mean);
        var /= static_cast<double>(means.size() - 1);
        e.err = std::sqrt(var / static_cast<double>(means.size()));
        return e;
    }
};

Estimate difference(const Blocked& a, const Blocked& b) {
    Blocked d(static_cast<int>(a.sum.size()));
    for (std::size_t k = 0; k < a.sum.size(); ++k)
        if (a.weight[k] > 0 && b.weight[k] > 0) d.add(static_cast<int>(k), a.sum[k] / a.weight[k] - b.sum[k] / b.weight[k]);
    return d.estimate();
}

}  // namespace

BedStats bed_stats(TrajectoryReader& in, double width, int columns, int blocks) {
    const TrajectoryMeta& m = in.meta();
    if (m.frames < 2) throw InputError(in.name() + ": the header announces fewer than 2 frames");
    if (blocks < 1) throw InputError("--blocks must be at least 1");
    if (columns < 1 || static_cast<long long>(columns) * blocks > max_column_blocks)
        throw InputError(in.name() + ": " + std::to_string(columns) + " columns x " + std::to_string(blocks) +
                         " blocks: expected at least 1 column and at most " + std::to_string(max_column_blocks) +
                         " columns x blocks (see --columns and the header's width)");
    BedStats s;
    s.column_width = width / columns;
    s.blocks = blocks;
    const long long pairs = m.frames - 1;
    const long long per_block = (pairs + blocks - 1) / blocks;
    Blocked height(blocks), vx2(blocks), centre(blocks), walls(blocks);
    std::vector<Blocked> col(columns, Blocked(blocks));
    s.column_samples.assign(columns, 0);
    // Centre: the middle third of the columns; walls: the two outermost on each side.
    const int c0 = columns / 3, c1 = columns - columns / 3;  // [c0, c1)
    const int wall_cols = std::max(1, std::min(2, columns / 4));
    s.centre = "columns " + std::to_string(c0 + 1) + "-" + std::to_string(c1);
    s.walls = "columns 1-" + std::to_string(wall_cols) + " and " + std::to_string(columns - wall_cols + 1) + "-" +
              std::to_string(columns);
    const int f = m.fields();
    Frame prev, cur;
    in.next(prev);
    long long n = 0;
    while (in.next(cur)) {
        const int b = static_cast<int>(n / per_block);
        const double dt = cur.t - prev.t;
        if (!(dt > 0)) throw InputError(in.name() + ": frame times do not increase at frame " + std::to_string(n + 2));
        for (long long k = 0; k < m.particles; ++k) {
            const double x = prev.data[f * k], h0 = prev.data[f * k + 1] - prev.y_bottom;
            const double h1 = cur.data[f * k + 1] - cur.y_bottom;
            height.add(b, h0);
            if (m.velocities) vx2.add(b, static_cast<double>(prev.data[f * k + 2]) * prev.data[f * k + 2]);
            const double column = std::floor(x / s.column_width);  // compared before the cast: x may be huge
            if (!(column >= 0 && column < columns)) continue;
            const int c = static_cast<int>(column);
            const double vy = (h1 - h0) / dt;
            col[c].add(b, vy);
            ++s.column_samples[c];
            if (c >= c0 && c < c1) centre.add(b, vy);
            if (c < wall_cols || c >= columns - wall_cols) walls.add(b, vy);
        }
        std::swap(prev, cur);
        ++n;
    }
    s.frames = n + 1;
    s.height = height.estimate();
    s.vx2 = m.velocities ? vx2.estimate() : Estimate{std::nan(""), std::nan("")};
    for (const auto& c : col) s.column_vy.push_back(c.estimate());
    s.centre_minus_walls = difference(centre, walls);
    // Finite inputs can still overflow a sum (absurd heights, times closer
    // than the velocities allow): refuse rather than print inf.
    std::vector<Estimate> all = s.column_vy;
    all.insert(all.end(), {s.height, s.vx2, s.centre_minus_walls});
    for (const Estimate& e : all)
        if (std::isinf(e.mean) || std::isinf(e.err))
            throw InputError(in.name() + ": the stream's values are too large to average (a sum overflows)");
    return s;
}

void write_bed_stats(const BedStats& s, const Header& source, std::FILE* out, const std::string& command) {
    Header h = source;
    h.add_provenance("bedstats", command);
    h.add("blocks", std::to_string(s.blocks));
    h.add("height_mean", s.height.mean);
    h.add("height_err", s.height.err);
    h.add("vx2_mean", s.vx2.mean);
    h.add("vx2_err", s.vx2.err);
    h.add("centre", s.centre);
    h.add("walls", s.walls);
    h.add("vy_centre_minus_walls", s.centre_minus_walls.mean);
    h.add("vy_centre_minus_walls_err", s.centre_minus_walls.err);
    TableWriter t(out, "bedstats", 1, h, {"column", "x_centre", "vy", "vy_err", "samples"});
    for (std::size_t c = 0; c < s.column_vy.size(); ++c) {
        t.cell(static_cast<long long>(c + 1));
        t.cell((static_cast<double>(c) + 0.5) * s.column_width);
        t.cell(s.column_vy[c].mean);
        t.cell(s.column_vy[c].err);
        t.cell(s.column_samples[c]);
        t.end_row();
    }
}

}  // namespace vt
