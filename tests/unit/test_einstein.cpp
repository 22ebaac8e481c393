// Flow and temps from counts (lib/einstein.hpp): exact values, flags, honest
// errors, compatibility checks and the tables' round trip.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <unistd.h>
#include <vector>

#include "einstein.hpp"
#include "errors.hpp"
#include "rng.hpp"
#include "stats.hpp"

namespace {

vt::Counts make_counts(const std::string& name, int nx, int ny, double ell, int blocks) {
    vt::Counts k;
    k.source = name;
    k.grid.nx = nx, k.grid.ny = ny, k.grid.ell = ell;
    k.blocks = blocks;
    k.block_frames = 10;
    k.cells.assign(static_cast<std::size_t>(blocks) * nx * ny, vt::CellCounts{});
    k.header.add("mass", "1");
    k.header.add("gravity", "10");
    k.header.add("sample_dt", "0.01");
    k.header.add("scene.cells.nx", std::to_string(nx));
    k.header.add("scene.run.seed", name);
    k.header.add("grid", vt::format_grid(k.grid));
    k.header.add("blocks", std::to_string(blocks));
    k.header.add("program", "test " + name);
    return k;
}

void set(vt::Counts& k, int block, int i, int j, std::uint64_t occ, std::uint64_t xp, std::uint64_t xm,
         std::uint64_t yp, std::uint64_t ym) {
    vt::CellCounts& c = k.cells[static_cast<std::size_t>(block) * k.grid.cells() + k.grid.index(i, j)];
    c.occupancy = occ, c.xp = xp, c.xm = xm, c.yp = yp, c.ym = ym;
}

const vt::FlowRecord& cell(const std::vector<vt::FlowRecord>& rows, int i, int j) {
    for (const auto& r : rows)
        if (r.i == i && r.j == j) return r;
    FAIL("no row for cell " << i << "," << j);
    return rows.front();
}

struct TempPath {
    std::string path;
    TempPath() {
        char name[] = "/tmp/vt-test-einstein-XXXXXX";
        int fd = mkstemp(name);
        REQUIRE(fd >= 0);
        close(fd);
        path = name;
    }
    ~TempPath() { std::remove(path.c_str()); }
};

// Sample standard deviation and mean of z-values.
struct Spread {
    double mean = 0, sd = 0;
};
Spread spread(const std::vector<double>& z) {
    Spread s;
    for (double v : z) s.mean += v;
    s.mean /= z.size();
    for (double v : z) s.sd += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(s.sd / (z.size() - 1));
    return s;
}

}  // namespace

TEST_CASE("einstein: flow of identical blocks is exact, with zero errors", "[einstein]") {
    std::vector<vt::Counts> base = {make_counts("a", 2, 1, 0.5, 4)};
    for (int b = 0; b < 4; ++b) set(base[0], b, 1, 1, 100, 30, 10, 10, 10);
    const auto rows = vt::compute_flow(base);
    REQUIRE(rows.size() == 2);
    const auto& r = cell(rows, 1, 1);
    CHECK(r.occupancy == 400);
    CHECK(r.Jx == Approx(0.5 * 0.2).epsilon(1e-14));
    CHECK(r.Jy == 0);
    CHECK(r.Jx_err == Approx(0).margin(1e-15));
    CHECK(r.Pxout == Approx(0.4).epsilon(1e-14));
    CHECK(r.Pyout == Approx(0.2).epsilon(1e-14));
    CHECK(r.ex == 0);
    CHECK(!std::signbit(r.ex));  // no "-0" in the table
    CHECK(r.ey == 1);
    CHECK(r.Pperp == Approx(0.2).epsilon(1e-14));
    CHECK(r.flag == "ok");
    // e_perp = (-Jy, Jx)/|J| turns J by +90 degrees.
    for (int b = 0; b < 4; ++b) set(base[0], b, 1, 1, 100, 10, 10, 10, 30);
    const auto down = cell(vt::compute_flow(base), 1, 1);
    CHECK(down.ex == 1);
    CHECK(down.ey == 0);
    CHECK(down.Pperp == Approx(0.2).epsilon(1e-14));
}

TEST_CASE("einstein: flow errors are the jackknife of the ratio of block sums", "[einstein]") {
    std::vector<vt::Counts> base = {make_counts("a", 1, 1, 2.0, 5)};
    const int xp[5] = {30, 25, 41, 28, 33}, xm[5] = {10, 12, 9, 15, 11}, occ[5] = {100, 90, 130, 110, 95};
    std::vector<double> num, den;
    for (int b = 0; b < 5; ++b) {
        set(base[0], b, 1, 1, occ[b], xp[b], xm[b], 3, 4);
        num.push_back(2.0 * (xp[b] - xm[b]));
        den.push_back(occ[b]);
    }
    const auto r = vt::compute_flow(base).front();
    const vt::Estimate want = vt::jackknife_ratio(num, den);
    CHECK(r.Jx == Approx(want.value).epsilon(1e-14));
    CHECK(r.Jx_err == Approx(want.error).epsilon(1e-12));
    CHECK(r.Jx_err > 0);
}

TEST_CASE("einstein: empty, zero-flow and one-block cells are flagged, never inf", "[einstein]") {
    std::vector<vt::Counts> base = {make_counts("a", 4, 1, 1, 3)};
    for (int b = 0; b < 3; ++b) {
        set(base[0], b, 2, 1, 100, 10, 10, 5, 5);  // J = 0 exactly
        set(base[0], b, 3, 1, 100, 12, 8, 5, 6);   // J small and noisy
    }
    set(base[0], 1, 4, 1, 100, 30, 10, 0, 0);  // occupied in one block only
    const auto rows = vt::compute_flow(base);
    const auto& empty = cell(rows, 1, 1);
    CHECK(empty.flag == "empty");
    CHECK(empty.occupancy == 0);
    CHECK((std::isnan(empty.Jx) && std::isnan(empty.Jx_err) && std::isnan(empty.Pperp) && std::isnan(empty.ex)));
    const auto& zero = cell(rows, 2, 1);
    CHECK(zero.flag == "flow_unresolved");
    CHECK(zero.Jx == 0);
    CHECK((std::isnan(zero.ex) && std::isnan(zero.ey) && std::isnan(zero.Pperp) && std::isnan(zero.Pperp_err)));
    CHECK(cell(rows, 3, 1).flag == "ok");  // identical blocks: zero error, J resolved
    const auto& lone = cell(rows, 4, 1);
    CHECK(lone.flag == "too_few_blocks");
    CHECK(lone.Jx == 0.2);
    CHECK(std::isnan(lone.Jx_err));
    for (const auto& r : rows)
        for (double v : {r.Jx, r.Jx_err, r.Jy, r.Jy_err, r.Pxout, r.Pyout, r.ex, r.ey, r.Pperp, r.Pperp_err})
            CHECK(!std::isinf(v));

    std::vector<vt::Counts> one = {make_counts("b", 1, 1, 1, 1)};
    set(one[0], 0, 1, 1, 100, 30, 10, 10, 10);
    const auto r1 = vt::compute_flow(one).front();
    CHECK(r1.flag == "too_few_blocks");
    CHECK(r1.Jx == 0.2);
    CHECK(r1.ey == 1);
    CHECK(std::isnan(r1.Jx_err));
}

TEST_CASE("einstein: flow estimates scatter by their error bars (multinomial counts)", "[einstein]") {
    // Every cell and block draws its moves with exact probabilities; the
    // z-values (estimate - exact) / error must have unit spread. B = 40
    // blocks: a t distribution with 39 degrees of freedom has sd 1.03; with
    // 400 cells the sample sd is known to about +-4%.
    const int nx = 20, ny = 20, B = 40;
    const double ell = 0.5, P = 0.1, dx = 0.04, dy = 0.01;
    const double pxp = P + dx / 2, pxm = P - dx / 2, pyp = P + dy / 2, pym = P - dy / 2;
    std::vector<vt::Counts> base = {make_counts("m", nx, ny, ell, B)};
    vt::Rng rng(2024);
    for (int b = 0; b < B; ++b)
        for (int c = 0; c < nx * ny; ++c) {
            const int n = 500 + static_cast<int>(rng.below(1000));
            std::uint64_t k[4] = {0, 0, 0, 0};
            for (int t = 0; t < n; ++t) {
                const double u = rng.uniform();
                if (u < pxp) ++k[0];
                else if (u < pxp + pxm) ++k[1];
                else if (u < pxp + pxm + pyp) ++k[2];
                else if (u < pxp + pxm + pyp + pym) ++k[3];
            }
            set(base[0], b, c % nx + 1, c / nx + 1, n, k[0], k[1], k[2], k[3]);
        }
    const double Jx = ell * dx, Jy = ell * dy, J = std::hypot(Jx, Jy), ex = -Jy / J, ey = Jx / J;
    const double Pperp = std::fabs(ex * (pxp + pxm) + ey * (pyp + pym));
    std::vector<double> zx, zy, zp, ze;
    for (const auto& r : vt::compute_flow(base)) {
        REQUIRE(r.flag == "ok");
        zx.push_back((r.Jx - Jx) / r.Jx_err);
        zy.push_back((r.Jy - Jy) / r.Jy_err);
        zp.push_back((r.Pperp - Pperp) / r.Pperp_err);
        // e_perp's error to first order in J's errors: sigma_theta = |J x sigma| / |J|^2.
        const double j2 = r.Jx * r.Jx + r.Jy * r.Jy;
        const double st = std::hypot(r.Jx * r.Jy_err, r.Jy * r.Jx_err) / j2;
        ze.push_back((r.ex - ex) / (std::fabs(r.ey) * st));
    }
    for (const auto* z : {&zx, &zy, &zp, &ze}) {
        const Spread s = spread(*z);
        INFO("mean " << s.mean << " sd " << s.sd);
        CHECK(std::fabs(s.mean) < 0.25);
        CHECK(s.sd > 0.85);
        CHECK(s.sd < 1.2);
    }
}

TEST_CASE("einstein: temps from exact counts, with their flags", "[einstein]") {
    // mass 1, gravity 10: f = 10 f_over_mg. Baseline P_perp along (0,1) = 0.2.
    std::vector<vt::Counts> base = {make_counts("b", 4, 1, 1, 4)};
    for (int b = 0; b < 4; ++b)
        for (int i = 2; i <= 4; ++i) set(base[0], b, i, 1, 100, 30, 10, 10, 10);
    std::vector<vt::Counts> probes = {make_counts("p1", 4, 1, 1, 4), make_counts("p2", 4, 1, 1, 4)};
    probes[0].header.add("force_cell", "2 1 0 1 0.5");
    probes[0].header.add("force_cell", "3 1 0 1 0.5");
    probes[0].header.add("force_cell", "1 1 0 1 0.5");
    probes[1].header.add("force_cell", "2 1 0 1 0.1");
    probes[1].header.add("force_cell", "4 1 0 1 0.1");
    const int noisy_yp[4] = {8, 2, 7, 4};
    for (int b = 0; b < 4; ++b) {
        set(probes[0], b, 2, 1, 100, 30, 10, 20, 10);  // J_perp = 0.1
        set(probes[0], b, 3, 1, 100, 30, 10, 5, 25);   // J_perp = -0.2
        set(probes[0], b, 1, 1, 100, 30, 10, 20, 10);  // empty in the baseline
        set(probes[1], b, 2, 1, 200, 60, 20, 22, 18);  // J_perp = 0.02
        set(probes[1], b, 4, 1, 100, 30, 10, noisy_yp[b], 5);
    }
    const auto rows = vt::compute_temps(base, probes);
    REQUIRE(rows.size() == 5);
    // ordered by (j, i, f_over_mg)
    CHECK((rows[0].i == 1 && rows[1].i == 2 && rows[2].i == 2 && rows[3].i == 3 && rows[4].i == 4));
    CHECK((rows[1].f_over_mg == 0.1 && rows[2].f_over_mg == 0.5));
    CHECK(rows[0].flag == "empty");
    CHECK(std::isnan(rows[0].T));
    CHECK(std::isnan(rows[0].Pperp));
    CHECK(rows[0].Jperp == Approx(0.1));
    // T = (f/2) P_perp ell^2 / J_perp
    CHECK(rows[2].f == 5);
    CHECK(rows[2].Jperp == Approx(0.1).epsilon(1e-14));
    CHECK(rows[2].Pperp == Approx(0.2).epsilon(1e-14));
    CHECK(rows[2].T == Approx(2.5 * 0.2 / 0.1).epsilon(1e-13));
    CHECK(rows[2].T_err == Approx(0).margin(1e-12));
    CHECK(rows[2].flag == "ok");
    CHECK(rows[1].T == Approx(0.5 * 0.2 / 0.02).epsilon(1e-13));
    CHECK(rows[3].flag == "drift_negative");
    CHECK(rows[3].Jperp == Approx(-0.2).epsilon(1e-14));
    CHECK(std::isnan(rows[3].T));
    CHECK(rows[4].flag == "drift_unresolved");  // J_perp = 0.0025 +- 0.0137689 (tests/data/einstein-flags.md)
    CHECK(rows[4].Jperp == Approx(0.0025).epsilon(1e-12));
    CHECK(rows[4].Jperp_err == Approx(0.0137689).epsilon(1e-5));
    CHECK(std::isnan(rows[4].T_err));
}

TEST_CASE("einstein: T's error combines baseline and probe blocks in quadrature", "[einstein]") {
    std::vector<vt::Counts> base = {make_counts("b", 1, 1, 1, 6)};
    std::vector<vt::Counts> probes = {make_counts("p", 1, 1, 1, 5)};
    probes[0].header.add("force_cell", "1 1 1 0 0.2");
    const int byp[6] = {100, 110, 95, 105, 98, 102}, pxp[5] = {150, 160, 145, 155, 149};
    std::vector<double> pn, pd, jn, jd;
    for (int b = 0; b < 6; ++b) {
        set(base[0], b, 1, 1, 1000, byp[b], 100, 7, 9);
        pn.push_back(byp[b] + 100);
        pd.push_back(1000);
    }
    for (int b = 0; b < 5; ++b) {
        set(probes[0], b, 1, 1, 1000, pxp[b], 100, 3, 3);
        jn.push_back(pxp[b] - 100);
        jd.push_back(1000);
    }
    const auto r = vt::compute_temps(base, probes).front();
    const vt::Estimate P = vt::jackknife_ratio(pn, pd), J = vt::jackknife_ratio(jn, jd);
    CHECK(r.Pperp == Approx(P.value).epsilon(1e-14));
    CHECK(r.Jperp == Approx(J.value).epsilon(1e-14));
    CHECK(r.Jperp_err == Approx(J.error).epsilon(1e-12));
    const double T = 0.5 * 2 * P.value / J.value;
    CHECK(r.T == Approx(T).epsilon(1e-13));
    // To first order: (sigma_T / T)^2 = (sigma_P / P)^2 + (sigma_J / J)^2.
    CHECK(r.T_err == Approx(T * std::hypot(P.error / P.value, J.error / J.value)).epsilon(0.03));
    CHECK(r.flag == "ok");
}

TEST_CASE("einstein: replicas combine, other scenes and roles are refused", "[einstein]") {
    std::vector<vt::Counts> base = {make_counts("b1", 2, 2, 1, 3), make_counts("b2", 2, 2, 1, 3)};
    for (auto& k : base)
        for (int b = 0; b < 3; ++b) set(k, b, 1, 1, 100, 30, 10, 10, 10);
    base[1].header.add("scene.run.duration", "5");  // in one header only, but may differ
    base[1].header.add("command", "other");
    const auto rows = vt::compute_flow(base);
    CHECK(rows.front().occupancy == 600);

    auto other = base;
    other[1].grid.nx = 3;
    other[1].header.set("grid", "3 2 1 vessel");
    CHECK_THROWS_WITH(vt::compute_flow(other),
                      Catch::Contains("b1 and b2 describe different scenes or grids: "
                                      "'grid' is '2 2 1 vessel' in b1 but '3 2 1 vessel' in b2"));
    other = base;
    other[1].header.set("scene.cells.nx", "5");
    CHECK_THROWS_WITH(vt::compute_flow(other), Catch::Contains("'scene.cells.nx' is '2' in b1 but '5' in b2"));
    other = base;
    other[0].header.add("scene.drive.omega", "6.2");
    CHECK_THROWS_WITH(vt::compute_flow(other),
                      Catch::Contains("'scene.drive.omega'") && Catch::Contains("no such line"));
    other = base;
    other[1].header.set("gravity", "98");
    CHECK_THROWS_WITH(vt::compute_flow(other), Catch::Contains("'gravity'"));

    std::vector<vt::Counts> probes = {make_counts("p", 2, 2, 1, 3)};
    CHECK_THROWS_WITH(vt::compute_temps(base, probes), Catch::Contains("p: no force_cell lines"));
    probes[0].header.add("force_cell", "1 1 0 1 0.1");
    CHECK_THROWS_WITH(vt::compute_flow({base[0], probes[0]}), Catch::Contains("b1 and p differ in 'force_cell'"));
    CHECK_NOTHROW(vt::compute_flow(probes));  // the flow of forced runs
    CHECK_THROWS_WITH(vt::compute_temps(probes, probes), Catch::Contains("given with --base"));
    CHECK_NOTHROW(vt::compute_temps(base, probes));
    probes[0].header.set("force_cell", "1 1 0 2 0.1");
    CHECK_THROWS_WITH(vt::compute_temps(base, probes), Catch::Contains("not a unit vector"));
    probes[0].header.set("force_cell", "3 1 0 1 0.1");
    CHECK_THROWS_WITH(vt::compute_temps(base, probes), Catch::Contains("outside"));
    probes[0].header.set("force_cell", "1 1 0 1 -0.1");
    CHECK_THROWS_WITH(vt::compute_temps(base, probes), Catch::Contains("f_over_mg < 0"));

    // Two probe files with the same force_cell line are one row.
    probes[0].header.set("force_cell", "1 1 0 1 0.1");
    std::vector<vt::Counts> two = {probes[0], probes[0]};
    two[1].source = "p-replica";
    for (auto& k : two)
        for (int b = 0; b < 3; ++b) set(k, b, 1, 1, 100, 30, 10, 20, 10);
    const auto t = vt::compute_temps(base, two);
    REQUIRE(t.size() == 1);
    CHECK(t.front().Jperp == Approx(0.1));
    const vt::Header h = vt::einstein_header(base, two);
    CHECK(h.all("base_file") == std::vector<std::string>{"b1", "b2"});
    CHECK(h.get("base_blocks", "t") == "6");
    CHECK(h.get("probe_blocks", "t") == "6");
    CHECK(h.all("force_cell").size() == 1);
}

TEST_CASE("einstein: flow and temps tables read back", "[einstein]") {
    std::vector<vt::Counts> base = {make_counts("b", 3, 2, 0.5, 3)};
    for (int b = 0; b < 3; ++b) {
        set(base[0], b, 2, 1, 100 + b, 30, 10, 10 + b, 10);
        set(base[0], b, 3, 2, 100, 10, 10, 5, 5);
    }
    const auto rows = vt::compute_flow(base);
    TempPath tmp;
    std::FILE* out = std::fopen(tmp.path.c_str(), "w");
    vt::write_flow_table(out, vt::einstein_header(base, {}), rows);
    std::fclose(out);
    const vt::FlowTable ft = vt::read_flow_table(tmp.path);
    CHECK(ft.grid.nx == 3);
    CHECK(ft.cells.size() == 6);
    const vt::FlowRecord* r = ft.find(2, 1);
    REQUIRE(r);
    const auto& want = cell(rows, 2, 1);
    CHECK(r->Jx == want.Jx);
    CHECK(r->Jy_err == want.Jy_err);
    CHECK(r->ex == want.ex);
    CHECK(r->ey == want.ey);
    CHECK(r->occupancy == want.occupancy);
    CHECK(r->flag == "ok");
    CHECK(ft.find(1, 1)->flag == "empty");
    CHECK(std::isnan(ft.find(1, 1)->Jx));
    CHECK(ft.find(3, 2)->flag == "flow_unresolved");
    CHECK(ft.find(4, 1) == nullptr);

    std::vector<vt::Counts> probes = {make_counts("p", 3, 2, 0.5, 3)};
    probes[0].header.add("force_cell", vt::format_force_cell({2, 1, want.ex, want.ey, 0.2}));
    for (int b = 0; b < 3; ++b) set(probes[0], b, 2, 1, 100, 30, 10, 20 + b, 10);
    const auto temps = vt::compute_temps(base, probes);
    out = std::fopen(tmp.path.c_str(), "w");
    vt::write_temps_table(out, vt::einstein_header(base, probes), temps);
    std::fclose(out);
    const vt::TempsTable tt = vt::read_temps_table(tmp.path);
    REQUIRE(tt.rows.size() == 1);
    CHECK(tt.rows[0].T == temps[0].T);
    CHECK(tt.rows[0].T_err == temps[0].T_err);
    CHECK(tt.rows[0].f == 2);
    CHECK(tt.rows[0].flag == temps[0].flag);
    CHECK(tt.header.all("force_cell").size() == 1);
}
