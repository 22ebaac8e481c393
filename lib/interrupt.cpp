#include "interrupt.hpp"

#include <csignal>

namespace vt {

namespace {
volatile std::sig_atomic_t received = 0;
void on_stop_signal(int sig) { received = sig; }
}  // namespace

void catch_stop_signals() {
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    // SIGINT stays ignored where it was: a shell starts its background jobs
    // so, to keep Ctrl-C at the terminal from reaching them (its parent, e.g.
    // pipelines/checkpointed.sh, passes the stop on as SIGTERM).
    struct sigaction was {};
    if (sigaction(SIGINT, nullptr, &was) == 0 && was.sa_handler != SIG_IGN) sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

int stop_signal() { return received; }

const char* signal_name(int sig) { return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal"; }

}  // namespace vt
