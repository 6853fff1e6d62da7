// `certnav demo`: the embedded default (DESIGN §5) on a bundled floor plan (MIT Building 31): the
// certified disc cover with its picture, a hybrid run of 5 robots whose deadlocks are escaped with
// certified paths, the offline check of that run, and its verification report — under a minute.
#include "approx_command.hpp"
#include "commands.hpp"
#include "simulate_command.hpp"

#include "certnav/analysis/run_check.hpp"
#include "certnav/reports/report.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>

namespace certnav::cli {

Runner add_demo_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "demo",
      "The embedded default: certified disc cover of a bundled floor plan, a hybrid run with certified "
      "escapes, its offline check and its report");
  auto out = std::make_shared<std::string>("certnav-demo");
  cmd->add_option("--out", *out, "Output folder")->capture_default_str();
  return [out] {
    namespace fs = std::filesystem;
    const fs::path root(*out);
    const std::string scene = (fs::path(scenes_dir()) / "mit-building31.json").string();
    progress("1/4 certified disc cover of " + scene);
    ApproxRequest approx;
    approx.input = scene;
    approx.out_dir = (root / "approx").string();
    if (const int code = run_approx(approx); code != 0) return code;
    progress("2/4 hybrid run, 5 robots");
    SimulateRequest run;
    run.scene = scene;
    run.method = Method::kHybrid;
    run.robots = 5;
    run.out = (root / "run").string();
    const int run_code = run_simulate(run);
    progress("3/4 offline check of the run");
    const RunCheckReport check = check_run(root / "run");
    std::size_t failed = 0;
    for (const ClaimVerdict& v : check.verdicts) failed += v.holds ? 0 : 1;
    std::cout << fmt::format("check: {} of {} claims hold\n", check.verdicts.size() - failed, check.verdicts.size());
    progress("4/4 report");
    const ReportSummary report =
        write_report({root / "approx", root / "run"}, root / "report", [](const std::string& line) { progress(line); });
    (void)report;
    std::cout << fmt::format("demo: open {} (the cover alone: {})\n",
                             (fs::absolute(root) / "report" / "index.html").string(),
                             (root / "approx" / "approx.svg").string());
    return run_code != 0 ? run_code : (failed == 0 ? 0 : 1);
  };
}

}  // namespace certnav::cli
