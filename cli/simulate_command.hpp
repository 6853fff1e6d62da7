#pragma once
// `certnav simulate SCENE`: one closed-loop run with its monitors (DESIGN §2, §4, §5).

#include "certnav/sim/simulate_run.hpp"

namespace certnav::cli {

/// \brief The command line's request is sim's RunRequest (the manifest's invocation).
using SimulateRequest = RunRequest;

/// \brief Runs, writes the run directory, prints a one-line summary; returns DESIGN §5's exit code.
int run_simulate(const SimulateRequest& request);

}  // namespace certnav::cli
