#pragma once
// A child process of this program with a wall-clock cap: `certnav bench` and `certnav falsify` run
// each simulation as a child `certnav simulate` (isolation: a crash or a kill costs that run only, and
// OMPL's process-wide seed stays per run, so results do not depend on the scheduling).

#include <filesystem>
#include <string>
#include <vector>

namespace certnav::cli {

/// \brief Spawns `args` (args[0] the program), stdout and stderr to `log`; the child dies with this process.
/// Returns its exit code, 128 + the signal that ended it, or −1 when it was killed after `cap_s` wall seconds.
int run_child(const std::vector<std::string>& args, const std::filesystem::path& log, double cap_s);

}  // namespace certnav::cli
