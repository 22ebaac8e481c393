#pragma once
// Test helpers for the DEM tests: scene files written to a temporary file,
// the paper scenes of pipelines/scenes/, and small measurements over an
// Engine's state. Header-only: the unit-test binary globs tests/unit/*.cpp
// only.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include "dem/engine.hpp"
#include "scene.hpp"

namespace vt_test {

// A file with the given content in the temporary directory, removed when
// the object goes.
class TempFile {
public:
    explicit TempFile(const std::string& content, const std::string& suffix = ".ini") {
        std::string pattern = (std::filesystem::temp_directory_path() / ("vt-dem-test-XXXXXX" + suffix)).string();
        std::vector<char> buf(pattern.begin(), pattern.end());
        buf.push_back('\0');
        const int fd = mkstemps(buf.data(), static_cast<int>(suffix.size()));
        if (fd < 0) throw std::runtime_error("cannot create a temporary file from " + pattern);
        close(fd);
        path_ = buf.data();
        std::ofstream(path_, std::ios::binary) << content;
    }
    ~TempFile() { std::remove(path_.c_str()); }
    TempFile(const TempFile&) = delete;
    TempFile& operator=(const TempFile&) = delete;
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

// The source tree, from where this header lives (tests/support/).
inline std::string source_dir() {
    return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path().string();
}

// pipelines/scenes/NAME.ini with overrides "section.key=value".
inline vt::Scene paper_scene(const std::string& name, const std::vector<std::string>& overrides = {}) {
    return vt::load_scene(source_dir() + "/pipelines/scenes/" + name + ".ini", overrides);
}

// A scene from its text (a temporary file, read back by load_scene).
inline vt::Scene scene_from_text(const std::string& ini, const std::vector<std::string>& overrides = {}) {
    TempFile f(ini);
    return vt::load_scene(f.path(), overrides);
}

// Lowest height above the bottom of any disk centre.
inline double lowest_height(const vt::Engine& e) {
    double low = 1e300;
    for (std::size_t k = 0; k < e.size(); ++k) low = std::min(low, e.state().y[k] - e.bottom());
    return low;
}

// Whether every position and velocity of the state is finite.
inline bool all_finite(const vt::Engine& e) {
    const vt::State& s = e.state();
    for (std::size_t k = 0; k < e.size(); ++k)
        if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k]) || !std::isfinite(s.vx[k]) || !std::isfinite(s.vy[k]))
            return false;
    return true;
}

// The message of the Error that f() throws; "(nothing thrown)" if none (an
// exception of another type propagates and fails the test).
template <class Error, class F>
std::string error_message(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(nothing thrown)";
}

// Least-squares slope of y against x.
inline double fitted_slope(const std::vector<double>& x, const std::vector<double>& y) {
    const double n = static_cast<double>(x.size());
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        sx += x[k];
        sy += y[k];
        sxx += x[k] * x[k];
        sxy += x[k] * y[k];
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace vt_test
