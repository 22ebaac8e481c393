// cellify's checkpoints (docs/formats/checkpoint.md): the counter's state,
// and the count that writes them and resumes from them.
//
// Saved: the finished blocks, the histogram of the block in progress, the
// cell of every selected particle at the last frame (the first half of the
// next pair), the frame, block, move and skip counts, the stream's header,
// its position (frames and bytes) and the time of its last frame. Not saved:
// the histogram slots of the last pair (recomputed by every frame), and
// what the options and the header give again (grid, block layout, the
// selected particles), which a resumed count checks are the same.
#include <cmath>
#include <iostream>
#include <sys/stat.h>

#include "checkpoint.hpp"
#include "counts.hpp"
#include "errors.hpp"
#include "header.hpp"
#include "interrupt.hpp"

namespace vt {

static constexpr std::size_t columns = 7;  // the CellCounts fields

void CellCounter::save(CheckpointWriter& w) const {
    w.add_int("counter.frames", frames_);
    w.add_int("counter.blocks", blocks_);
    w.add_int("counter.moves", static_cast<long long>(moves_));
    w.add_int("counter.skipped", static_cast<long long>(skipped_));
    w.array("counter.ci", ci_);
    w.array("counter.cj", cj_);
    w.array("counter.cell", cell_);
    w.array("counter.hist", histogram());
    std::vector<std::uint64_t> out;
    out.reserve(out_.size() * columns);
    for (const CellCounts& c : out_)
        out.insert(out.end(), {c.occupancy, c.xp, c.xm, c.yp, c.ym, c.diagonal, c.skipped});
    w.array("counter.out", out);
}

void CellCounter::restore(const CheckpointReader& r) {
    frames_ = r.get_int("counter.frames");
    blocks_ = static_cast<int>(r.get_int("counter.blocks"));
    moves_ = static_cast<std::uint64_t>(r.get_int("counter.moves"));
    skipped_ = static_cast<std::uint64_t>(r.get_int("counter.skipped"));
    const int cells = grid_.cells();
    // The blocks the frames so far opened: pair n is in block n / block_frames.
    const long long opened = frames_ >= 2 ? (frames_ - 2) / block_frames_ + 1 : 0;
    if (frames_ < 0 || blocks_ != opened)
        throw InputError(r.path() + ": inconsistent counter: " + std::to_string(blocks_) + " blocks after " +
                         std::to_string(frames_) + " frames");
    r.array("counter.ci", ci_, count_);
    r.array("counter.cj", cj_, count_);
    r.array("counter.cell", cell_, count_);
    std::vector<std::uint64_t> hist;
    r.array("counter.hist", hist, hist_size_);  // one histogram, however many copies count it
    std::fill(hist_.begin(), hist_.end(), 0);
    std::copy(hist.begin(), hist.end(), hist_.begin());
    // cell_ indexes the histogram: out of range, it would write out of bounds.
    for (std::int32_t c : cell_)
        if (c < 0 || c > cells) throw InputError(r.path() + ": counter cell out of range");
    std::vector<std::uint64_t> out;
    r.array("counter.out", out, static_cast<std::size_t>(std::max(blocks_ - 1, 0)) * cells * columns);
    out_.resize(out.size() / columns);
    for (std::size_t k = 0; k < out_.size(); ++k) {
        const std::uint64_t* v = &out[k * columns];
        out_[k] = {v[0], v[1], v[2], v[3], v[4], v[5], v[6]};
    }
}

namespace {

bool regular_file(std::FILE* f) {
    struct stat st;
    return fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode);
}

// The run's counting options as the checkpoint records them, to refuse a
// resume that would count otherwise.
std::vector<Header::Entry> count_identity(const CountPlan& plan, const CountOptions& opt) {
    return {{"grid", format_grid(plan.grid)},
            {"block_frames", std::to_string(plan.block_frames)},
            {"species_filter", opt.species.empty() ? "all" : opt.species}};
}

}  // namespace

std::optional<Counts> count_checkpointed(std::FILE* in, const std::string& name, const CountOptions& opt,
                                         bool allow_truncated, const CountCheckpoints& ck, CountSummary& summary) {
    const bool keep = !ck.path.empty();
    // Before the header is read: a signal that comes while the upstream
    // starts must not kill the count (see stop_on_signal below).
    if (keep) catch_stop_signals();
    // A stream that ends early is what a stopped upstream leaves: with
    // checkpoints it is the point to resume from, not an error.
    std::optional<CheckpointReader> from;
    std::optional<TrajectoryReader> reader;
    if (ck.resume.empty()) {
        reader.emplace(in, name, allow_truncated || keep);
    } else {
        from.emplace(ck.resume, "cellify");
        const long long frames = from->get_int("stream_frames"), bytes = from->get_int("stream_bytes");
        if (frames < 1 || bytes < 0) throw InputError(ck.resume + ": inconsistent stream position");
        const StreamPosition at{frames, static_cast<std::uint64_t>(bytes)};
        reader.emplace(in, name, from->header("stream_header"), at, allow_truncated || keep);
    }
    const TrajectoryMeta& meta = reader->meta();
    const CountPlan plan = plan_counts(meta, name, opt);
    CellCounter counter(plan.grid, plan.block_frames, plan.first, plan.count, meta.fields());
    double last_t = 0;  // the time of the last frame counted
    const long long resumed_at = reader->frames_read();
    if (from) {
        for (const auto& [key, value] : count_identity(plan, opt))
            if (from->get(key) != value)
                throw InputError(ck.resume + ": the checkpoint counts with " + key + " '" + from->get(key) +
                                 "', this run with '" + value + "'");
        counter.restore(*from);
        if (counter.frames() != resumed_at)
            throw InputError(ck.resume + ": inconsistent checkpoint: " + std::to_string(counter.frames()) +
                             " frames counted, the stream position says " + std::to_string(resumed_at));
        last_t = from->get_double("last_t");
    }

    auto save = [&] {
        CheckpointWriter w("cellify");
        w.add("fingerprint", stream_fingerprint(meta.header));
        const StreamPosition at = reader->position();
        w.add_int("stream_frames", at.frames);
        w.add_int("stream_bytes", static_cast<long long>(at.bytes));
        w.add_double("last_t", last_t);
        for (const auto& [key, value] : count_identity(plan, opt)) w.add(key, value);
        counter.save(w);
        w.header("stream_header", meta.header);
        w.commit(ck.path);
    };
    const CheckpointSchedule schedule(keep ? ck.every : 0, meta.sample_dt);
    // A signal stops the count of a file at once; with a pipe the count goes
    // on to the stream's end, where the upstream, stopped by the same signal
    // (Ctrl-C, a killed process group), ends it after its own checkpoint.
    const bool stop_on_signal = keep && regular_file(in);

    Frame frame;
    while (reader->next(frame)) {
        if (from && reader->frames_read() == resumed_at + 1 &&
            !(std::fabs(frame.t - (last_t + meta.sample_dt)) <= 0.5 * meta.sample_dt))
            throw InputError(name + ": does not continue the stream of " + ck.resume + ": its first frame is at t = " +
                             format_double(frame.t) + ", the frame after the checkpoint's at t = " +
                             format_double(last_t + meta.sample_dt) +
                             " (resume the upstream from its checkpoint of the same frame)");
        counter.add(frame);
        last_t = frame.t;
        const long long f = reader->frames_read() - 1;
        if (f + 1 == meta.frames) continue;  // the last frame: the table follows
        const bool stop = stop_on_signal && stop_signal();
        if (stop || schedule.due(f)) save();
        if (stop) {
            std::cerr << "cellify: stopped by " << signal_name(stop_signal()) << " after " << reader->frames_read()
                      << " of " << meta.frames << " frames: checkpoint " << ck.path << " (continue with --resume "
                      << ck.path << " on the stream after its first " << reader->position().bytes << " bytes)\n";
            return std::nullopt;
        }
    }
    if (keep && reader->truncated()) {
        if (from && reader->frames_read() == resumed_at)
            throw InputError(name + ": the resumed stream is empty: its upstream wrote nothing after the checkpoint "
                                    "(did it refuse to resume?); " + ck.resume + " is left as it was");
        if (reader->frames_read() == 0) {
            std::cerr << "cellify: the stream ended before its first frame: nothing to checkpoint\n";
            return std::nullopt;
        }
        save();
        std::cerr << "cellify: the stream ended after " << reader->frames_read() << " of " << meta.frames
                  << " frames (its upstream stopped): checkpoint " << ck.path << " (continue with --resume "
                  << ck.path << " on the upstream's resumed stream)\n";
        return std::nullopt;
    }
    Counts table = finish_counts(*reader, name, opt, plan, counter, summary);
    summary.resumed_frames = resumed_at;
    return table;
}

}  // namespace vt
