// `certnav report DIR... [--out DIR]` (DESIGN §5): the verification report of runs and experiments.
#include "commands.hpp"

#include "certnav/reports/report.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

namespace certnav::cli {

Runner add_report_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "report",
      "Verification report (self-contained index.html + SVG figures) of run, bench, falsify and approx directories");
  struct Options {
    std::vector<std::string> inputs;
    std::string out = "certnav-report";
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("DIR", opt->inputs,
                  "Run directories (certnav simulate), bench directories (certnav bench), falsify directories (certnav "
                  "falsify) and approx directories (certnav approx)")
      ->required();
  cmd->add_option("--out", opt->out, "Report directory (created if missing)")->capture_default_str();
  return [opt]() -> int {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::filesystem::path> inputs(opt->inputs.begin(), opt->inputs.end());
    const ReportSummary s = write_report(inputs, opt->out, [](const std::string& line) { progress(line); });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << fmt::format(
        "report: {} run(s), {}{} experiment(s), {} figures in {:.2f} s; open {}\n", s.runs,
        s.falsifications > 0 ? fmt::format("{} falsification(s), ", s.falsifications) : std::string(), s.benches,
        s.figures, wall, (std::filesystem::absolute(opt->out) / "index.html").string());
    return 0;
  };
}

}  // namespace certnav::cli
