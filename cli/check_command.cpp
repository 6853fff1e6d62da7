// `certnav check DIR`: re-checks a run directory offline (analysis/run_check.hpp) and prints a verdict per claim.
#include "commands.hpp"

#include "certnav/analysis/run_check.hpp"

#include <fmt/format.h>

#include <iostream>
#include <memory>

namespace certnav::cli {

Runner add_check_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("check", "Re-check a run directory offline: exact clearances, claims, events");
  auto dir = std::make_shared<std::string>();
  cmd->add_option("DIR", *dir, "A run directory written by certnav simulate")->required();
  return [dir]() -> int {
    const RunCheckReport report = check_run(*dir);
    for (const ClaimVerdict& v : report.verdicts) {
      std::cout << fmt::format("{:<40} {}  {}\n", v.claim, v.holds ? "holds" : "FAILS", v.detail);
    }
    std::cout << (report.all_hold() ? "check: every claim holds\n" : "check: VIOLATION or MISMATCH\n");
    return report.all_hold() ? 0 : 1;
  };
}

}  // namespace certnav::cli
