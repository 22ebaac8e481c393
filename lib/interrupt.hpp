#pragma once
// SIGINT and SIGTERM as a request to stop at the next point where the
// output is whole (a frame boundary) instead of dying in the middle of a
// write: the handler only records the signal (async-signal-safe), and the
// long loops of dem, probe and cellify poll stop_signal().
namespace vt {

// Installs the handlers (SA_RESTART: reads and writes in progress resume);
// SIGINT not where it is ignored (a background job of a shell script).
void catch_stop_signals();
// The signal received since catch_stop_signals(), or 0.
int stop_signal();
// "SIGINT", "SIGTERM" (for messages).
const char* signal_name(int sig);

}  // namespace vt
