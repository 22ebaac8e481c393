#pragma once
// Bulk figures of a bed from its trajectory (bedstats): mean height of the
// disks above the bottom, <vx^2>, and the time-averaged vertical velocity
// per column in the vessel frame, each with a standard error from block
// means. The column velocity is the mean of dh/dt over consecutive frames,
// h = y - y_bottom, filed under the column of the first frame: in the mean
// this is exact however coarse the sampling (the displacements telescope).
#include <cstdio>
#include <string>
#include <vector>

#include "trajectory.hpp"

namespace vt {

struct Estimate {
    double mean = 0, err = 0;  // err: standard error from the block means (nan with < 2 blocks)
};

struct BedStats {
    Estimate height;                 // mean y - y_bottom over disks and frames
    Estimate vx2;                    // <vx^2> (nan without velocities in the stream)
    std::vector<Estimate> column_vy; // per column of width `column_width`, from x = 0
    std::vector<long long> column_samples;
    Estimate centre_minus_walls;     // mean vy of the centre columns minus that of the wall columns
    double column_width = 1;
    long long frames = 0;
    int blocks = 0;
    std::string centre, walls;       // which columns, for the report
};

// Reads the whole stream. `columns` of equal width cover [0, width).
BedStats bed_stats(TrajectoryReader& in, double width, int columns, int blocks);

void write_bed_stats(const BedStats& s, const Header& source, std::FILE* out, const std::string& command);

}  // namespace vt
