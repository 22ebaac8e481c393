#include "experiment.hpp"

#include <set>
#include <vector>

#include "errors.hpp"
#include "io.hpp"

namespace vt {

static bool is_experiment_key(const std::string& key) {
    if (key.rfind("scene.", 0) == 0) return key != "scene.run.seed" && key != "scene.run.duration";
    return key == "grid" || key == "mass" || key == "gravity" || key == "sample_dt" || key == "species" ||
           key == "species_filter";
}

void require_same_experiment(const Header& a, const std::string& a_name, const Header& b,
                             const std::string& b_name) {
    std::set<std::string> keys;
    for (const Header* h : {&a, &b})
        for (const auto& e : h->entries())
            if (is_experiment_key(e.first)) keys.insert(e.first);
    for (const auto& key : keys) {
        const auto va = a.all(key), vb = b.all(key);
        if (va == vb) continue;
        auto show = [](const std::vector<std::string>& v) {
            return v.empty() ? std::string("(no such line)") : "'" + truncate_for_message(join(v, "; ")) + "'";
        };
        throw InputError(a_name + " and " + b_name + " describe different scenes or grids: '" + key + "' is " +
                         show(va) + " in " + a_name + " but " + show(vb) + " in " + b_name);
    }
}

}  // namespace vt
