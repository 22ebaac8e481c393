#pragma once
// What every tool's thin main shares: catching errors once, mapping them to
// exit codes, the provenance line, and stderr reporting.
#include <functional>
#include <string>
#include <vector>

namespace vt {

// Runs body(); on an exception prints "tool: error: what" on stderr and
// returns 2 (InputError, option errors) or 1 (anything else). Returns body's
// status otherwise. Output written to stdout is flushed and checked: a failed
// write (disk full, closed pipe) is a runtime failure.
int run_tool(const char* tool, const std::function<int()>& body);

// The command line as a single shell-quoted string, for output headers.
std::string command_line(int argc, char** argv);

// True when stderr is a terminal (progress on by default then).
bool stderr_is_tty();

}  // namespace vt
