#pragma once
// Runs the certnav executable (path compiled in as CERTNAV_BINARY) and captures stdout + stderr.

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <string>
#include <vector>

namespace certnav::test {

struct RunResult {
  int exit_code = -1;
  std::string output;
};

inline std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

inline RunResult run_certnav(const std::vector<std::string>& args) {
  std::string command = shell_quote(CERTNAV_BINARY);
  for (const auto& a : args) command += " " + shell_quote(a);
  command += " 2>&1";
  RunResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

/// \brief `certnav check --skip-proof DIR`'s verdict on a genuine run: every claim recomputed and holding but
/// the closed-loop proof, which is not checked (so the check exits 1). For tests of long runs whose point is
/// elsewhere: the proof costs 2–15× a run's wall time and has tests of its own.
inline bool holds_but_the_proof(const RunResult& check) {
  return check.exit_code == 1 &&
         check.output.find("check: FAILED: 0 claims fail, 1 not checked") != std::string::npos &&
         check.output.find("closed_loop.solution                     NOT CHECKED") != std::string::npos;
}

/// \brief `certnav check DIR` on a genuine run: every claim recomputed and holding; exit 0 when the run
/// succeeded, 1 otherwise (a run that did not succeed is not evidence of success, however sound).
[[nodiscard]] inline RunResult expect_check_sound(const std::string& dir, bool succeeded) {
#ifdef CERTNAV_TESTS_SANITIZED
  // Sanitized, the proof of a whole run costs ~300× the run: these checks leave it out there (the proof's code
  // runs sanitized in TraceReplay.*, CheckProve.* and DefectProver.*, and whole in the Release pass).
  RunResult quick = run_certnav({"check", "--skip-proof", dir});
  quick.exit_code = holds_but_the_proof(quick) ? (succeeded ? 0 : 1) : -100;
  return quick;
#endif
  RunResult check = run_certnav({"check", dir});
  const std::string verdict = succeeded ? "; status success" : "; the run did not reach its goals (status ";
  if (check.output.find("check: every claim holds, all ") == std::string::npos) check.exit_code = -100;
  if (check.exit_code != (succeeded ? 0 : 1) || check.output.find(verdict) == std::string::npos) {
    check.exit_code = -100;  // the caller's EXPECT shows the output
  }
  return check;
}

}  // namespace certnav::test
