#include "experiment.hpp"

#include <map>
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

// Every line of each experiment key, in order; one pass, so that headers of
// many lines are compared in n log n, not n^2.
static std::map<std::string, std::vector<std::string>> experiment_keys(const Header& h) {
    std::map<std::string, std::vector<std::string>> out;
    for (const auto& e : h.entries())
        if (is_experiment_key(e.first)) out[e.first].push_back(e.second);
    return out;
}

void require_same_experiment(const Header& a, const std::string& a_name, const Header& b,
                             const std::string& b_name) {
    const auto ka = experiment_keys(a), kb = experiment_keys(b);
    std::set<std::string> keys;
    for (const auto* k : {&ka, &kb})
        for (const auto& e : *k) keys.insert(e.first);
    static const std::vector<std::string> none;
    auto lines = [](const std::map<std::string, std::vector<std::string>>& k, const std::string& key)
        -> const std::vector<std::string>& {
        const auto it = k.find(key);
        return it == k.end() ? none : it->second;
    };
    for (const auto& key : keys) {
        const auto &va = lines(ka, key), &vb = lines(kb, key);
        if (va == vb) continue;
        auto show = [](const std::vector<std::string>& v) {
            return v.empty() ? std::string("(no such line)") : "'" + truncate_for_message(join(v, "; ")) + "'";
        };
        throw InputError(a_name + " and " + b_name + " describe different scenes or grids: '" + key + "' is " +
                         show(va) + " in " + a_name + " but " + show(vb) + " in " + b_name);
    }
}

}  // namespace vt
