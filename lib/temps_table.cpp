#include "temps_table.hpp"

#include <cmath>
#include <tuple>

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
        for (double v : {r.f_over_mg, r.f, r.Jperp, r.Jperp_err, r.Pperp, r.T, r.T_err}) w.cell(v);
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
        double* v[] = {&rec.f_over_mg, &rec.f, &rec.Jperp, &rec.Jperp_err, &rec.Pperp, &rec.T, &rec.T_err};
        for (std::size_t k = 0; k < 7; ++k) *v[k] = t.number(r, 2 + k);
        // einstein always knows the force; a row without one cannot be placed on T(f).
        if (!std::isfinite(rec.f))
            throw InputError(where_row(t, r) + ": column f: expected a finite force, found nan");
        rec.flag = flag_word(t, r, 9);
        tt.rows.push_back(rec);
    }
    return tt;
}

}  // namespace vt
