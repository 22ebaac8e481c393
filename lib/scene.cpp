#include "scene.hpp"

#include <boost/program_options/parsers.hpp>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "errors.hpp"
#include "options.hpp"
#include "trajectory.hpp"

namespace po = boost::program_options;

namespace vt {

namespace {

// The keys a scene may state, by section; "species" stands for every
// [species.NAME] section.
const std::map<std::string, std::set<std::string>> known_keys = {
    {"vessel", {"width", "wall_factor", "side_walls", "lid"}},
    {"drive", {"amplitude", "omega"}},
    {"gravity", {"g"}},
    {"particles", {"count", "diameter", "mass"}},
    {"contact", {"k", "eta", "e", "tc"}},
    {"species", {"count", "diameter", "mass", "k", "eta", "e", "tc"}},
    {"friction", {"mu", "kt_over_k", "etat_over_eta"}},
    {"run", {"steps_per_contact", "equilibrate", "duration", "sample_every", "seed", "max_overlap", "max_wall_overlap"}},
    {"cells", {"ell", "nx", "ny", "frame", "region"}},
};

constexpr std::size_t max_species = 255;
// Bounds that keep a hostile scene from overflowing dem's 64-bit step and
// frame counts (10^15 steps: 30 years at a million steps a second) or its
// lattice and neighbour columns (the width in diameters of the largest disk).
constexpr double max_run_steps = 1e15, max_width_diameters = 1e6;

struct RawValue {
    std::string value;
    std::string origin;  // "file:line" or "--set"
};

// Raw "section.key" -> value, in first-seen order for species.
struct RawScene {
    std::map<std::string, RawValue> values;
    std::vector<std::string> species_order;
    std::string source;

    // Splits "species.NAME.key" / "section.key" and checks it is known.
    void check_key(const std::string& key, const std::string& origin) {
        std::size_t dot = key.find('.');
        std::string section = key.substr(0, dot);
        std::string name = dot == std::string::npos ? "" : key.substr(dot + 1);
        if (section == "species") {
            std::size_t dot2 = name.find('.');
            std::string sp = name.substr(0, dot2);
            std::string k = dot2 == std::string::npos ? "" : name.substr(dot2 + 1);
            if (sp.empty() || sp.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
                                  std::string::npos)
                throw InputError(origin + ": bad species name in '" + key + "' (letters, digits, _ and -)");
            if (!known_keys.at("species").count(k))
                throw InputError(origin + ": unknown key '" + key + "'");
            if (std::find(species_order.begin(), species_order.end(), sp) == species_order.end()) {
                // The engine's limit, checked here so that a scene of many
                // sections is refused before this search grows quadratic.
                if (species_order.size() == max_species)
                    throw InputError(origin + ": more than " + std::to_string(max_species) + " species");
                species_order.push_back(sp);
            }
            return;
        }
        auto it = known_keys.find(section);
        if (dot == std::string::npos || it == known_keys.end() || !it->second.count(name))
            throw InputError(origin + ": unknown key '" + key + "'");
    }

    void put(const std::string& key, const std::string& value, const std::string& origin, bool override) {
        check_key(key, origin);
        auto it = values.find(key);
        if (it != values.end() && !override)
            throw InputError(origin + ": key '" + key + "' given twice (first at " + it->second.origin + ")");
        values[key] = {value, origin};
    }

    bool has(const std::string& key) const { return values.count(key) != 0; }
    std::string where(const std::string& key) const {
        auto it = values.find(key);
        return (it == values.end() ? source : it->second.origin) + ": key '" + key + "'";
    }
    double number(const std::string& key, double fallback) const {
        auto it = values.find(key);
        return it == values.end() ? fallback : parse_double(it->second.value, where(key));
    }
    double required(const std::string& key) const {
        if (!has(key)) throw InputError(source + ": missing required key '" + key + "'");
        return number(key, 0);
    }
    long long integer(const std::string& key, long long fallback) const {
        auto it = values.find(key);
        return it == values.end() ? fallback : parse_int(it->second.value, where(key));
    }
    std::string text(const std::string& key, const std::string& fallback) const {
        auto it = values.find(key);
        return it == values.end() ? fallback : it->second.value;
    }
};

// Line numbers for messages: Boost reports none, so find "key =" lines ourselves.
std::map<std::string, int> key_lines(const std::string& path) {
    std::map<std::string, int> lines;
    std::ifstream in(path);
    std::string line, section;
    for (int n = 1; std::getline(in, line); ++n) {
        std::size_t a = line.find_first_not_of(" \t");
        if (a == std::string::npos || line[a] == '#') continue;
        if (line[a] == '[') {
            section = line.substr(a + 1, line.find(']') - a - 1);
            continue;
        }
        std::size_t eq = line.find('=');
        if (eq == std::string::npos) continue;
        std::string key = line.substr(a, eq - a);
        key.erase(key.find_last_not_of(" \t") + 1);
        lines.emplace(section.empty() ? key : section + "." + key, n);
    }
    return lines;
}

// The first line Boost reads as `text` (what it keeps of a line: up to a '#',
// without the white space around), or 0.
int line_of(const std::string& path, const std::string& text) {
    std::ifstream in(path);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        line.erase(std::min(line.find('#'), line.size()));
        const std::size_t a = line.find_first_not_of(" \t\r\n"), b = line.find_last_not_of(" \t\r\n");
        if (a != std::string::npos && line.compare(a, b + 1 - a, text) == 0) return n;
    }
    return 0;
}

RawScene read_raw(const std::string& path, const std::vector<std::string>& overrides) {
    RawScene raw;
    raw.source = path;
    std::ifstream in(path);
    if (!in) throw InputError(path + ": cannot open scene file");
    po::options_description none;
    po::parsed_options parsed(&none);
    try {
        parsed = po::parse_config_file(in, none, true);
    } catch (const po::invalid_config_file_syntax& e) {
        const std::string found = e.tokens();  // not what(): see option_error_text
        const int n = line_of(path, found);
        throw InputError(path + (n > 0 ? ":" + std::to_string(n) : "") +
                         ": expected '[section]' or 'key = value', found '" + found + "'");
    } catch (po::error& e) {
        throw InputError(path + ": " + option_error_text(e));
    }
    auto lines = key_lines(path);
    for (const auto& opt : parsed.options) {
        auto ln = lines.find(opt.string_key);
        std::string origin = path + (ln == lines.end() ? "" : ":" + std::to_string(ln->second));
        raw.put(opt.string_key, opt.value.empty() ? "" : opt.value.front(), origin, false);
    }
    for (const auto& o : overrides) {
        std::size_t eq = o.find('=');
        if (eq == std::string::npos || eq == 0)
            throw InputError("--set '" + o + "': expected section.key=value");
        raw.put(o.substr(0, eq), o.substr(eq + 1), "--set " + o.substr(0, eq), true);
    }
    return raw;
}

// A species' contact law from its (k, eta) or (e, tc) keys under `prefix`.
Calibration read_law(const RawScene& raw, const std::string& prefix, double mass) {
    const bool ke = raw.has(prefix + "k") || raw.has(prefix + "eta");
    const bool et = raw.has(prefix + "e") || raw.has(prefix + "tc");
    if (ke && et)
        throw InputError(raw.source + ": contradictory keys: give either '" + prefix + "k, " + prefix +
                         "eta' or '" + prefix + "e, " + prefix + "tc', not both");
    const double m_eff = mass / 2;  // two-body reduced mass (SPEC §3)
    if (et) {
        double e = raw.required(prefix + "e"), tc = raw.required(prefix + "tc");
        if (!(e > 0 && e <= 1)) throw InputError(raw.where(prefix + "e") + ": expected 0 < e <= 1");
        if (!(tc > 0)) throw InputError(raw.where(prefix + "tc") + ": expected tc > 0");
        return calibrate_from_e_tc(e, tc, m_eff);
    }
    if (!ke) throw InputError(raw.source + ": missing required key '" + prefix + "k' (or '" + prefix + "e')");
    double k = raw.required(prefix + "k"), eta = raw.required(prefix + "eta");
    if (!(k > 0)) throw InputError(raw.where(prefix + "k") + ": expected k > 0");
    if (!(eta >= 0)) throw InputError(raw.where(prefix + "eta") + ": expected eta >= 0");
    return calibrate_from_k_eta(k, eta, m_eff);
}

void require(bool ok, const RawScene& raw, const std::string& key, const std::string& expected) {
    if (!ok) throw InputError(raw.where(key) + ": expected " + expected + ", found '" + raw.text(key, "") + "'");
}

}  // namespace

long long Scene::particles() const {
    long long n = 0;
    for (const auto& s : species) n += s.count;
    return n;
}

ContactLaw Scene::pair_law(std::size_t a, std::size_t b) const {
    const auto& la = species[a].law;
    const auto& lb = species[b].law;
    return {(la.k + lb.k) / 2, (la.eta + lb.eta) / 2};
}

ContactLaw Scene::wall_law(std::size_t a) const {
    return {species[a].law.k * wall_factor, species[a].law.eta * wall_factor};
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
    RawScene raw = read_raw(path, overrides);
    Scene s;
    s.source = path;

    s.width = raw.required("vessel.width");
    require(s.width > 0, raw, "vessel.width", "a width > 0");
    s.wall_factor = raw.number("vessel.wall_factor", 1);
    require(s.wall_factor > 0, raw, "vessel.wall_factor", "a factor > 0");
    std::string walls = raw.text("vessel.side_walls", "moving");
    require(walls == "moving" || walls == "fixed", raw, "vessel.side_walls", "'moving' or 'fixed'");
    s.side_walls_move = walls == "moving";
    if (raw.has("vessel.lid")) {
        s.lid = raw.number("vessel.lid", 0);
        require(s.lid > 0, raw, "vessel.lid", "a lid height above the bottom > 0");
    }
    s.amplitude = raw.required("drive.amplitude");
    s.omega = raw.required("drive.omega");
    require(s.amplitude >= 0, raw, "drive.amplitude", "an amplitude >= 0");
    require(s.omega >= 0, raw, "drive.omega", "an angular frequency >= 0");
    s.g = raw.number("gravity.g", 98);
    require(s.g >= 0, raw, "gravity.g", "g >= 0 (downward)");

    const bool one = raw.has("particles.count") || raw.has("particles.diameter") || raw.has("particles.mass");
    if (one && !raw.species_order.empty())
        throw InputError(path + ": contradictory sections: give either [particles] and [contact] or [species.NAME] sections, not both");
    if (!raw.species_order.empty()) {
        for (const char* k : {"k", "eta", "e", "tc"})
            if (raw.has(std::string("contact.") + k))
                throw InputError(raw.where(std::string("contact.") + k) +
                                 ": with [species.NAME] sections each species states its own contact law; [contact] is for [particles]");
        s.multi_species = true;
        for (const auto& name : raw.species_order) {
            const std::string p = "species." + name + ".";
            Species sp;
            sp.name = name;
            sp.count = raw.integer(p + "count", -1);
            if (!raw.has(p + "count")) throw InputError(path + ": missing required key '" + p + "count'");
            require(sp.count >= 0 && sp.count <= max_particles, raw, p + "count",
                    "a count from 0 to " + std::to_string(max_particles));
            sp.diameter = raw.number(p + "diameter", 1);
            sp.mass = raw.number(p + "mass", 1);
            require(sp.diameter > 0, raw, p + "diameter", "a diameter > 0");
            require(sp.mass > 0, raw, p + "mass", "a mass > 0");
            sp.law = read_law(raw, p, sp.mass);
            s.species.push_back(sp);
        }
    } else {
        Species sp;
        sp.name = "all";
        if (!raw.has("particles.count")) throw InputError(path + ": missing required key 'particles.count'");
        sp.count = raw.integer("particles.count", 0);
        sp.diameter = raw.number("particles.diameter", 1);
        sp.mass = raw.number("particles.mass", 1);
        require(sp.diameter > 0, raw, "particles.diameter", "a diameter > 0");
        require(sp.mass > 0, raw, "particles.mass", "a mass > 0");
        sp.law = read_law(raw, "contact.", sp.mass);
        s.species.push_back(sp);
    }
    require(s.particles() >= 1 && s.particles() <= max_particles, raw,
            s.multi_species ? "species." + raw.species_order.front() + ".count" : "particles.count",
            "1 to " + std::to_string(max_particles) + " particles in all");
    double largest = 0;
    for (const auto& sp : s.species) largest = std::max(largest, sp.diameter);
    require(s.width <= max_width_diameters * largest, raw, "vessel.width",
            "a width of at most " + format_double(max_width_diameters) + " diameters of the largest disk");

    s.mu = raw.number("friction.mu", 0);
    require(s.mu >= 0, raw, "friction.mu", "mu >= 0 (0: frictionless)");
    s.kt_over_k = raw.number("friction.kt_over_k", s.kt_over_k);
    s.etat_over_eta = raw.number("friction.etat_over_eta", s.etat_over_eta);
    require(s.kt_over_k > 0, raw, "friction.kt_over_k", "a ratio > 0");
    require(s.etat_over_eta >= 0, raw, "friction.etat_over_eta", "a ratio >= 0");

    long long spc = raw.integer("run.steps_per_contact", s.steps_per_contact);
    if (spc < 10)
        throw InputError(raw.where("run.steps_per_contact") + ": " + std::to_string(spc) +
                         " steps per contact is too coarse for the explicit integrator (refused below 10; 50 is the default)");
    require(spc <= 100000, raw, "run.steps_per_contact", "at most 100000");
    s.steps_per_contact = static_cast<int>(spc);
    s.equilibrate = raw.number("run.equilibrate", 0);
    s.duration = raw.number("run.duration", 0);
    require(s.equilibrate >= 0, raw, "run.equilibrate", "a time >= 0");
    require(s.duration >= 0, raw, "run.duration", "a time >= 0");
    s.sample_every = raw.integer("run.sample_every", s.sample_every);
    require(s.sample_every >= 1, raw, "run.sample_every", "at least 1 step");
    long long seed = raw.integer("run.seed", 1);
    require(seed >= 0, raw, "run.seed", "a seed >= 0");
    s.seed = static_cast<std::uint64_t>(seed);
    s.max_overlap = raw.number("run.max_overlap", s.max_overlap);
    require(s.max_overlap > 0 && s.max_overlap <= 1, raw, "run.max_overlap",
            "a fraction of a diameter in (0, 1]: at 1 two equal centres coincide");
    s.max_wall_overlap = raw.number("run.max_wall_overlap", s.max_wall_overlap);
    require(s.max_wall_overlap > 0 && s.max_wall_overlap <= 10, raw, "run.max_wall_overlap",
            "a depth past a wall in diameters, in (0, 10]");

    s.grid.ell = raw.number("cells.ell", 1);
    require(s.grid.ell > 0, raw, "cells.ell", "a cell size > 0");
    // Checked before narrowing to int: a truncated 2^32 + 11 would be 11.
    const long long nx = raw.integer("cells.nx", std::lround(std::min(s.width / s.grid.ell, 1e9)));
    const long long ny = raw.integer("cells.ny", nx);
    const std::string side = "1 to " + std::to_string(max_grid_side) + " cells";
    require(nx >= 1 && nx <= max_grid_side, raw, "cells.nx", side + " (default: width / ell)");
    require(ny >= 1 && ny <= max_grid_side, raw, "cells.ny", side + " (default: nx)");
    require(grid_size_ok(nx, ny), raw, "cells.ny", "at most " + std::to_string(max_grid_cells) + " cells in all");
    s.grid.nx = static_cast<int>(nx);
    s.grid.ny = static_cast<int>(ny);
    std::string frame = raw.text("cells.frame", "vessel");
    require(frame == "vessel" || frame == "lab", raw, "cells.frame", "'vessel' or 'lab'");
    s.grid.vessel_frame = frame == "vessel";
    if (raw.has("cells.region")) {
        std::istringstream in(raw.text("cells.region", ""));
        Region r;
        std::string extra;
        bool ok = static_cast<bool>(in >> r.i_min >> r.i_max >> r.j_min >> r.j_max) && !(in >> extra);
        require(ok && !r.empty() && r.i_min >= 1 && r.j_min >= 1 && r.i_max <= s.grid.nx && r.j_max <= s.grid.ny,
                raw, "cells.region", "'i_min i_max j_min j_max' inside the grid");
        s.region = r;
    } else {
        s.region = {1, s.grid.nx, 1, s.grid.ny};
    }

    // The step: the stiffest contact type, walls included, sets it.
    double tau = std::numeric_limits<double>::infinity();
    auto consider = [&](const ContactLaw& law, double m_eff, const std::string& what) {
        double t = time_scale(law.k, law.eta, m_eff);
        if (t < tau) {
            tau = t;
            s.stiffest = what;
        }
    };
    for (std::size_t a = 0; a < s.species.size(); ++a) {
        for (std::size_t b = a; b < s.species.size(); ++b) {
            double ma = s.species[a].mass, mb = s.species[b].mass;
            consider(s.pair_law(a, b), ma * mb / (ma + mb), s.species[a].name + "-" + s.species[b].name);
        }
        consider(s.wall_law(a), s.species[a].mass, s.species[a].name + "-wall");
    }
    s.dt = tau / s.steps_per_contact;
    if (!(s.dt > 0) || !std::isfinite(s.dt))
        throw InputError(path + ": the contact laws give no usable time step (dt = " + format_double(s.dt) +
                         ", set by " + s.stiffest + "): check k, eta, e, tc and the masses");
    const double steps = (s.equilibrate + s.duration) / s.dt + static_cast<double>(s.sample_every);
    if (!(steps <= max_run_steps))
        throw InputError(path + ": (run.equilibrate + run.duration) / dt + run.sample_every = " +
                         format_double(steps) + " steps at dt = " + format_double(s.dt) + ", more than the " +
                         format_double(max_run_steps) + " a run may take");
    return s;
}

Header Scene::echo() const {
    Header h;
    auto put = [&h](const std::string& k, const std::string& v) { h.add("scene." + k, v); };
    auto num = [&put](const std::string& k, double v) { put(k, format_double(v)); };
    num("vessel.width", width);
    num("vessel.wall_factor", wall_factor);
    put("vessel.side_walls", side_walls_move ? "moving" : "fixed");
    put("vessel.lid", std::isnan(lid) ? "none" : format_double(lid));
    num("drive.amplitude", amplitude);
    num("drive.omega", omega);
    num("gravity.g", g);
    for (const auto& sp : species) {
        const std::string p = multi_species ? "species." + sp.name + "." : "particles.";
        put(p + "count", std::to_string(sp.count));
        num(p + "diameter", sp.diameter);
        num(p + "mass", sp.mass);
        const std::string c = multi_species ? p : "contact.";
        num(c + "k", sp.law.k);
        num(c + "eta", sp.law.eta);
        num(c + "e", sp.law.e);
        put(c + "tc", sp.law.overdamped ? "nan" : format_double(sp.law.tc));
    }
    num("friction.mu", mu);
    if (friction()) {
        num("friction.kt_over_k", kt_over_k);
        num("friction.etat_over_eta", etat_over_eta);
    }
    put("run.steps_per_contact", std::to_string(steps_per_contact));
    num("run.equilibrate", equilibrate);
    num("run.duration", duration);
    put("run.sample_every", std::to_string(sample_every));
    put("run.seed", std::to_string(seed));
    num("run.max_overlap", max_overlap);
    num("run.max_wall_overlap", max_wall_overlap);
    num("cells.ell", grid.ell);
    put("cells.nx", std::to_string(grid.nx));
    put("cells.ny", std::to_string(grid.ny));
    put("cells.frame", grid.frame_name());
    put("cells.region", std::to_string(region.i_min) + " " + std::to_string(region.i_max) + " " +
                            std::to_string(region.j_min) + " " + std::to_string(region.j_max));
    num("derived.dt", dt);
    put("derived.dt_set_by", stiffest);
    num("derived.Gamma", g > 0 ? acceleration() : std::numeric_limits<double>::quiet_NaN());
    num("derived.sample_dt", dt * static_cast<double>(sample_every));
    return h;
}

}  // namespace vt
