// The counting rule and the counts table (lib/counts.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <unistd.h>
#include <vector>

#include "counts.hpp"
#include "errors.hpp"
#include "rng.hpp"

namespace {

struct TempPath {
    std::string path;
    TempPath() {
        char name[] = "/tmp/vt-test-counts-XXXXXX";
        int fd = mkstemp(name);
        REQUIRE(fd >= 0);
        close(fd);
        path = name;
    }
    ~TempPath() { std::remove(path.c_str()); }
};

vt::Frame frame(double y_bottom, std::vector<float> data) {
    vt::Frame f;
    f.y_bottom = y_bottom;
    f.data = std::move(data);
    return f;
}

// The SPEC's rule written the plain way, with Grid::cell, as the reference.
std::vector<vt::CellCounts> reference_counts(const vt::Grid& g, long long block_frames,
                                             const std::vector<vt::Frame>& frames, int fields) {
    const std::size_t particles = frames.front().data.size() / fields;
    const long long pairs = static_cast<long long>(frames.size()) - 1;
    const long long blocks = (pairs + block_frames - 1) / block_frames;
    std::vector<vt::CellCounts> out(static_cast<std::size_t>(blocks * g.cells()));
    for (long long n = 0; n < pairs; ++n)
        for (std::size_t p = 0; p < particles; ++p) {
            long i0, j0, i1, j1;
            const vt::Frame &a = frames[n], &b = frames[n + 1];
            g.cell(a.data[p * fields], a.data[p * fields + 1], a.y_bottom, i0, j0);
            g.cell(b.data[p * fields], b.data[p * fields + 1], b.y_bottom, i1, j1);
            if (!g.inside(i0, j0)) continue;
            vt::CellCounts& c = out[static_cast<std::size_t>((n / block_frames) * g.cells() + g.index(i0, j0))];
            ++c.occupancy;
            const long di = i1 - i0, dj = j1 - j0;
            if (std::labs(di) > 1 || std::labs(dj) > 1) {
                ++c.skipped;
                continue;
            }
            c.xp += di == 1, c.xm += di == -1, c.yp += dj == 1, c.ym += dj == -1;
            c.diagonal += di != 0 && dj != 0;
        }
    return out;
}

void check_equal(const std::vector<vt::CellCounts>& a, const std::vector<vt::CellCounts>& b) {
    REQUIRE(a.size() == b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        INFO("entry " << k);
        CHECK(a[k].occupancy == b[k].occupancy);
        CHECK(a[k].xp == b[k].xp);
        CHECK(a[k].xm == b[k].xm);
        CHECK(a[k].yp == b[k].yp);
        CHECK(a[k].ym == b[k].ym);
        CHECK(a[k].diagonal == b[k].diagonal);
        CHECK(a[k].skipped == b[k].skipped);
    }
}

const char* hand_stream =
    "vibrotemp-trajectory 1\nformat text\nparticles 2\nspecies a 1 0.5 1\nspecies b 1 0.5 1\nmass 1\n"
    "gravity 98\nsample_dt 0.1\nframes 5\nframe_fields t y_bottom\nparticle_fields x y\n"
    "scene.cells.ell 1\nscene.cells.nx 2\nscene.cells.ny 2\nscene.cells.frame vessel\nend_header\n"
    "0 0 0.5 0.5 1.5 1.5\n0.1 0 1.5 0.5 1.5 1.5\n0.2 0 1.5 1.5 0.5 1.5\n0.3 0 0.5 1.5 0.5 0.5\n"
    "0.4 0 0.5 0.5 0.5 0.5\n";

vt::Counts count_text(const std::string& text, const vt::CountOptions& opt, bool allow_truncated = false) {
    std::FILE* in = fmemopen(const_cast<char*>(text.data()), text.size(), "r");
    REQUIRE(in);
    vt::TrajectoryReader reader(in, "mem", allow_truncated);
    vt::CountSummary summary;
    vt::Counts k = vt::count_trajectory(reader, "mem", opt, summary);
    std::fclose(in);
    return k;
}

}  // namespace

TEST_CASE("counts: cell_coordinate equals Grid::cell, on boundaries and far away", "[counts]") {
    vt::Grid g;
    for (double ell : {1.0, 0.5, 0.7, 0.3, 3.0}) {
        g.ell = ell;
        vt::Rng rng(7);
        for (int k = 0; k < 20000; ++k) {
            // Multiples of ell and their float neighbours, and random values.
            double x = k % 2 ? (rng.uniform() - 0.3) * 40 : std::floor((rng.uniform() - 0.3) * 40) * ell;
            if (k % 4 == 2) x = std::nextafter(static_cast<float>(x), -1e30f);
            long i, j;
            g.cell(x, 0, 0, i, j);
            INFO("x = " << x << ", ell = " << ell);
            CHECK(vt::cell_coordinate(x / ell) == i);
        }
    }
    CHECK(vt::cell_coordinate(-0.0) == 1);
    CHECK(vt::cell_coordinate(-1e-300) == 0);
    CHECK(vt::cell_coordinate(-1.0) == 0);
    CHECK(vt::cell_coordinate(2.0) == 3);
    CHECK(vt::cell_coordinate(1e300) > 500'000'000);
    CHECK(vt::cell_coordinate(-1e300) < -500'000'000);
}

TEST_CASE("counts: the hand-worked moves (out of the grid, diagonal, skipped)", "[counts]") {
    vt::Grid g;
    g.nx = 2, g.ny = 2;
    // One particle: (1,1) -> (2,2) diagonal -> (0,2) with di = -2: skipped ->
    // (1,2) re-enters (its first frame is outside: not counted) -> (1,3) leaves upwards.
    std::vector<vt::Frame> f = {frame(0, {0.5f, 0.5f}), frame(0, {1.5f, 1.5f}), frame(0, {-0.5f, 1.5f}),
                                frame(0, {0.5f, 1.5f}), frame(0, {0.5f, 2.5f})};
    vt::CellCounter c(g, 2, 0, 1, 2);
    for (const auto& fr : f) c.add(fr);
    const auto k = c.finish();
    REQUIRE(c.blocks() == 2);
    REQUIRE(k.size() == 8);
    // block 0: pair 0 from (1,1): xp yp diagonal; pair 1 from (2,2): skipped
    CHECK(k[0].occupancy == 1);
    CHECK((k[0].xp == 1 && k[0].yp == 1 && k[0].diagonal == 1 && k[0].skipped == 0));
    CHECK((k[3].occupancy == 1 && k[3].skipped == 1 && k[3].xp + k[3].xm + k[3].yp + k[3].ym == 0));
    // block 1: pair 2 starts outside; pair 3 from (1,2): yp out of the grid
    CHECK((k[4 + 2].occupancy == 1 && k[4 + 2].yp == 1 && k[4 + 2].diagonal == 0));
    CHECK(k[4 + 0].occupancy + k[4 + 1].occupancy + k[4 + 3].occupancy == 0);
    CHECK(c.moves() == 3);  // the skipped jump, the diagonal and the exit; not the outside start
    CHECK(c.skipped() == 1);
}

TEST_CASE("counts: the counter equals the plain rule for random walks", "[counts]") {
    // A 5 x 4 grid, whose histogram the counter keeps in two copies, and a
    // 30 x 10 one, whose histogram is too large for copies (counts.hpp).
    for (int nx : {5, 30})
        for (int fields : {2, 4})
            for (double ell : {1.0, 0.5, 0.7})
                for (bool vessel : {true, false}) {
                    vt::Grid g;
                    g.ell = ell, g.nx = nx, g.ny = nx == 5 ? 4 : 10, g.vessel_frame = vessel;
                    vt::Rng rng((nx == 5 ? 0 : 1000) + fields * 100 + static_cast<int>(ell * 10) + vessel);
                    const int particles = 37, nframes = 203;
                    std::vector<float> xy(particles * fields);
                    for (int p = 0; p < particles; ++p) {
                        xy[p * fields] = static_cast<float>((g.nx + 1) * ell * rng.uniform() - 0.5 * ell);
                        xy[p * fields + 1] = static_cast<float>((g.ny + 1) * ell * rng.uniform() - 0.5 * ell);
                    }
                    std::vector<vt::Frame> frames;
                    for (int n = 0; n < nframes; ++n) {
                        const double yb = 0.8 * std::sin(0.37 * n);
                        std::vector<float> lab(xy);
                        for (int p = 0; p < particles; ++p) lab[p * fields + 1] += static_cast<float>(yb);
                        frames.push_back(frame(yb, lab));
                        for (int p = 0; p < particles; ++p) {
                            xy[p * fields] += static_cast<float>(0.6 * ell * rng.normal());  // some skip
                            xy[p * fields + 1] += static_cast<float>(0.6 * ell * rng.normal());
                        }
                    }
                    INFO("grid " << g.nx << " x " << g.ny << " fields " << fields << " ell " << ell << " vessel "
                                 << vessel);
                    vt::CellCounter c(g, 17, 0, particles, fields);
                    for (const auto& fr : frames) c.add(fr);
                    check_equal(c.finish(), reference_counts(g, 17, frames, fields));
                    CHECK(c.blocks() == (nframes - 1 + 16) / 17);
                }
}

TEST_CASE("counts: absurd finite coordinates are far outside, not undefined", "[counts]") {
    vt::Grid g;
    g.nx = 3, g.ny = 3;
    std::vector<vt::Frame> f = {frame(0, {1.5f, 1.5f, 1.5f, 1.5f}), frame(0, {1e30f, 1.5f, 1.5f, -3e38f}),
                                frame(0, {1.5f, 1.5f, 1.5f, 1.5f})};
    vt::CellCounter c(g, 10, 0, 2, 2);
    for (const auto& fr : f) c.add(fr);
    const auto k = c.finish();
    const int centre = g.index(2, 2);
    CHECK(k[centre].occupancy == 2);  // both leave at pair 0; nobody starts inside at pair 1
    CHECK(k[centre].skipped == 2);
}

TEST_CASE("counts: count_trajectory selects a species and carries the header", "[counts]") {
    vt::CountOptions opt;
    opt.blocks = 2;
    const vt::Counts all = count_text(hand_stream, opt);
    CHECK(all.block_frames == 2);
    CHECK(all.blocks == 2);
    CHECK(all.header.get("grid", "t") == "2 2 1 vessel");
    CHECK(all.header.get("species_filter", "t") == "all");
    CHECK(all.header.get("truncated", "t") == "no");
    CHECK(all.header.get("sample_dt", "t") == "0.1");
    // species a: (1,1) -> (2,1) -> (2,2) -> (1,2) -> (1,1)
    opt.species = "a";
    const vt::Counts a = count_text(hand_stream, opt);
    CHECK(a.header.get("species_filter", "t") == "a");
    CHECK(a.at(0, 0).xp == 1);
    CHECK(a.at(0, 1).yp == 1);
    CHECK(a.at(1, 3).xm == 1);
    CHECK(a.at(1, 2).ym == 1);
    std::uint64_t occ = 0;
    for (const auto& c : a.cells) occ += c.occupancy;
    CHECK(occ == 4);
    opt.species = "nope";
    CHECK_THROWS_WITH(count_text(hand_stream, opt),
                      Catch::Contains("no species 'nope'") && Catch::Contains("a, b"));
}

TEST_CASE("counts: a truncated stream keeps the block layout of the complete one", "[counts]") {
    std::string text = hand_stream;
    text = text.substr(0, text.rfind("0.4 0"));  // 4 of the 5 announced frames
    vt::CountOptions opt;
    opt.blocks = 2;  // from the announced 5 frames: block_frames 2
    CHECK_THROWS_AS(count_text(text, opt), vt::InputError);
    const vt::Counts k = count_text(text, opt, true);
    CHECK(k.header.get("truncated", "t") == "yes");
    CHECK(k.header.get("frames_read", "t") == "4");
    CHECK(k.block_frames == 2);
    CHECK(k.blocks == 2);  // pairs 0,1 | 2
}

TEST_CASE("counts: the grid comes from the header unless overridden", "[counts]") {
    vt::Header h;
    h.add("scene.cells.ell", "0.5");
    h.add("scene.cells.nx", "4");
    h.add("scene.cells.ny", "6");
    h.add("scene.cells.frame", "lab");
    vt::GridOptions none;
    const vt::Grid g = vt::resolve_grid(h, none, "s");
    CHECK((g.ell == 0.5 && g.nx == 4 && g.ny == 6 && !g.vessel_frame));
    vt::GridOptions some;
    some.nx = 7;
    some.frame = "vessel";
    const vt::Grid o = vt::resolve_grid(h, some, "s");
    CHECK((o.nx == 7 && o.ny == 6 && o.vessel_frame));
    CHECK(vt::parse_grid(vt::format_grid(o), "s").nx == 7);
    CHECK_THROWS_WITH(vt::resolve_grid(vt::Header{}, none, "s"),
                      Catch::Contains("no grid") && Catch::Contains("scene.cells.ell") &&
                          Catch::Contains("--ell"));
    some.frame = "moon";
    CHECK_THROWS_WITH(vt::resolve_grid(h, some, "s"), Catch::Contains("'vessel' or 'lab'"));
    CHECK_THROWS_AS(vt::parse_grid("3 0 1 vessel", "s"), vt::InputError);
    CHECK_THROWS_AS(vt::parse_grid("3 3 -1 vessel", "s"), vt::InputError);
}

TEST_CASE("counts: the table reads back what was written, and bad tables are refused", "[counts]") {
    vt::CountOptions opt;
    opt.block_frames = 3;
    const vt::Counts k = count_text(hand_stream, opt);
    TempPath tmp;
    {
        std::FILE* out = std::fopen(tmp.path.c_str(), "w");
        vt::write_counts(out, k);
        std::fclose(out);
    }
    const vt::Counts back = vt::read_counts(tmp.path);
    CHECK(back.blocks == k.blocks);
    CHECK(back.block_frames == 3);
    CHECK(back.grid.nx == 2);
    check_equal(back.cells, k.cells);

    auto rewrite = [&](const std::string& from, const std::string& to) {
        std::FILE* in = std::fopen(tmp.path.c_str(), "r");
        std::string text(1 << 16, '\0');
        text.resize(std::fread(&text[0], 1, text.size(), in));
        std::fclose(in);
        const auto pos = text.find(from);
        REQUIRE(pos != std::string::npos);
        text.replace(pos, from.size(), to);
        std::FILE* out = std::fopen(tmp.path.c_str(), "w");
        std::fwrite(text.data(), 1, text.size(), out);
        std::fclose(out);
    };
    rewrite("\n1\t2\t2\t", "\n1\t1\t2\t");  // block 1 cell (1,2) twice, (2,2) missing
    CHECK_THROWS_WITH(vt::read_counts(tmp.path), Catch::Contains("given twice"));
    rewrite("\n1\t1\t2\t", "\n1\t2\t2\t");
    rewrite("# blocks 2", "# blocks 3");
    CHECK_THROWS_WITH(vt::read_counts(tmp.path), Catch::Contains("one row per block and cell"));
    rewrite("# blocks 3", "# blocks 2");
    rewrite("\n0\t1\t1\t1\t1\t", "\n0\t1\t1\t0\t1\t");  // an xp move with no occupancy
    CHECK_THROWS_WITH(vt::read_counts(tmp.path), Catch::Contains("inconsistent counts"));
}

TEST_CASE("counts: the skipped-move warning starts above 1e-4 of the moves", "[counts]") {
    vt::CountSummary s;
    s.moves = 100000;
    s.skipped = 10;
    CHECK(s.warning().empty());
    s.skipped = 11;
    CHECK_THAT(s.warning(), Catch::Contains("11 of 100000 moves"));
}
