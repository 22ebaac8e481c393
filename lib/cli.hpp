#pragma once
// What every tool's thin main shares: catching errors once, mapping them to
// exit codes, the provenance line, and stderr reporting.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace vt {

// Runs body(); on an exception prints "tool: error: what" on stderr and
// returns 2 (InputError, option errors) or 1 (anything else). Returns body's
// status otherwise. Output written to stdout is flushed and checked: a failed
// write (disk full) is a runtime failure. A closed pipe ends the tool quietly
// by SIGPIPE (restored to its default action even if the parent ignored it).
int run_tool(const char* tool, const std::function<int()>& body);

// The exit status of a run stopped before its end (SIGINT, SIGTERM,
// --stop-after, an input that ended early under --checkpoint): its output is
// incomplete, and with --checkpoint its state is saved to be resumed.
inline constexpr int exit_stopped = 3;

// The command line as a single shell-quoted string, for output headers.
// The long options named in `skip` (each with its value, "--name VALUE" or
// "--name=VALUE") are left out.
std::string command_line(int argc, char** argv, const std::vector<std::string>& skip = {});

// True when stderr is a terminal (progress on by default then).
bool stderr_is_tty();

// For the simulators, which write ~0.4 kB per step (100 disks, a frame every
// 2 steps), 200 MB/s at full speed. stdout unbuffered in stdio: the
// trajectory writer composes blocks of about a MiB itself (TrajectoryWriter),
// which stdio then hands to write(2) as they are, where its own buffer would
// copy them (1 % of dem's time, docs/performance.md, session 12). When
// stdout is a pipe, a 1 MiB pipe (Linux F_SETPIPE_SZ; the default 64 KiB
// made `dem | cellify` hand over the CPU at every 80 frames: 30 % more wall
// time than dem alone, 6 % with 1 MiB).
void prepare_stream_stdout();

}  // namespace vt
