#include "temps_table.hpp"

#include <cmath>
#include <tuple>
#include <utility>

#include "errors.hpp"
#include "table.hpp"
#include "table_rows.hpp"

namespace vt {

const std::vector<std::string>& temps_table_columns() {
    static const std::vector<std::string> c = {"i",         "j",     "f_over_mg", "f", "Jperp",
                                               "Jperp_err", "Pperp", "T",         "T_err", "flag"};
    return c;
}

void write_temps_table(std::FILE* out, const Header& header, const std::vector<TempsRecord>& rows) {
    TableWriter w(out, "temps", 1, header, temps_table_columns());
    for (const auto& r : rows) {
        w.cell(static_cast<long long>(r.i));
        w.cell(static_cast<long long>(r.j));
        for (double v : r.numbers()) w.cell(v);
        w.cell(r.flag);
        w.end_row();
    }
}

TempsTable read_temps_table(const std::string& path) {
    const Table t = read_table_file(path, "temps", temps_table_columns());
    TempsTable tt{grid_table_of(t), {}};
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
        TempsRecord rec;
        std::tie(rec.i, rec.j) = grid_cell(t, r, tt.grid);
        rec.f_over_mg = t.number(r, 2);
        rec.f = t.number(r, 3);
        rec.Jperp = t.number(r, 4);
        rec.T = t.number(r, 7);
        // Errors and a probability.
        for (auto [v, c] : {std::pair{&rec.Jperp_err, 5}, {&rec.Pperp, 6}, {&rec.T_err, 8}})
            *v = nonnegative_or_nan(t, r, c);
        // einstein always knows the force; a row without one cannot be placed on T(f).
        if (!std::isfinite(rec.f))
            throw InputError(where_row(t, r) + ": column f: expected a finite force, found nan");
        rec.flag = flag_word(t, r, 9);
        require_finite_if_ok(t, r, rec.flag, 2, 9);
        tt.rows.push_back(rec);
    }
    return tt;
}

}  // namespace vt
