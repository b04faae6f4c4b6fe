#pragma once
// motioncued --latency-test SECONDS: a bare clock_nanosleep loop and the daemon's loop (engaged,
// fed by an in-process 100 Hz vehicle client over memq://) side by side in one run.

#include "motioncue/daemon/daemon_params.hpp"

namespace motioncue::app {
int run_latency_test(const EngineParams& engine, DaemonParams params, double seconds, bool realtime);
}
