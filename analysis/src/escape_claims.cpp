#include "escape_claims.hpp"

#include "certnav/certificates/tube_certificate.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace certnav {
namespace {

// What ties certificate `c` to the trace row `row` of this run; empty when everything does.
std::string tie_to_run(const TubeCertificate& c, const PreparedScene& prepared, const Funnel& funnel,
                       const RunTrace& trace, std::size_t row) {
  const EscapeRequest& r = c.request;
  const std::size_t n = prepared.scene.robots.size();
  if (r.radii != prepared.radii()) return "its radii are not the scene's";
  if (r.tau_m != funnel.tau_m || r.rho_m != funnel.rho_m) {
    return fmt::format("tau {} / rho {} m, the scene's funnel is tau {} / rho {} m", r.tau_m, r.rho_m, funnel.tau_m,
                       funnel.rho_m);
  }
  const Box& w = prepared.world.workspace;
  if (r.workspace.min != w.min || r.workspace.max != w.max) return "its workspace is not the scene's";
  std::set<int> robots(r.moving.begin(), r.moving.end());
  robots.insert(r.stationary.begin(), r.stationary.end());
  if (robots.size() != n || r.moving.size() + r.stationary.size() != n || *robots.begin() != 0 ||
      *robots.rbegin() != static_cast<int>(n) - 1) {
    return "moving and stationary robots are not a partition of the scene's robots";
  }
  if (r.path.empty() || r.stationary_positions.size() != r.stationary.size())
    return "no path, or held positions missing";
  for (std::size_t m = 0; m < r.moving.size(); ++m) {
    const auto i = static_cast<std::size_t>(r.moving[m]);
    if (r.path.front().size() != r.moving.size() || r.path.front()[m] != trace.x[row][i]) {
      return fmt::format("robot {}'s path does not start where the trace has it at t = {}", i, trace.t[row]);
    }
  }
  for (std::size_t s = 0; s < r.stationary.size(); ++s) {
    const auto j = static_cast<std::size_t>(r.stationary[s]);
    if (r.stationary_positions[s] != trace.x[row][j])
      return fmt::format("robot {} holds elsewhere than the trace has it", j);
  }
  return {};
}

}  // namespace

EscapeClaims check_escapes(const std::filesystem::path& dir, const RunSummary& summary, const PreparedScene& prepared,
                           const Funnel& funnel, const RunTrace& trace, const std::vector<MonitorEvent>& events) {
  EscapeClaims out;
  const auto add = [&](std::string claim, bool holds, std::string detail) {
    out.verdicts.push_back({std::move(claim), holds, std::move(detail)});
  };
  // Each certificate file read once for the claims below (the tie of every call, then the executed escapes).
  struct Loaded {
    TubeCertificate certificate;
    std::string error;  // the InputError's message when the file does not read as a certificate
  };
  std::map<std::string, Loaded> loaded;
  const auto load = [&](const std::string& file) -> const Loaded& {
    auto it = loaded.find(file);
    if (it != loaded.end()) return it->second;
    Loaded l;
    try {
      l.certificate = certificate_from_json(parse_json_file((dir / file).string()), (dir / file).string());
    } catch (const InputError& e) {
      l.error = e.what();
    }
    return loaded.emplace(file, std::move(l)).first->second;
  };
  // Every certificate of the run, re-verified from its file against the exact obstacles.
  std::size_t certificates = 0, rechecked = 0;
  for (const std::string& file : summary.certificates) {
    ++certificates;
    const std::string disagreement =
        file.empty() ? "not a file name" : recheck_certificate(prepared.world.geometry, dir / file);
    rechecked += disagreement.empty() ? 1U : 0U;
    if (!disagreement.empty()) add("certificate " + file, false, disagreement);
  }
  const auto certifications = std::count_if(events.begin(), events.end(), [](const MonitorEvent& e) {
    return e.type == EventType::kEscapeCertified || e.type == EventType::kEscapeRejected;
  });
  add("certificates.rechecked", rechecked == certificates && static_cast<std::size_t>(certifications) == certificates,
      fmt::format("{} of {} certificate files re-verified against the exact obstacles; {} certification events",
                  rechecked, certificates, certifications));

  // Every certificate tied to the run, executed or not: its planner call is at a row of the trace, names
  // the certificate's robots, and the certificate is of the robots where that row has them (a valid
  // certificate of another run, or of other positions, is caught here even when it never ran).
  std::size_t named = 0, tied = 0;
  std::multiset<std::string> named_files;  // each of the summary's certificates, named by one call
  for (const PlannerCallRecord& call : summary.planner_calls.value_or(std::vector<PlannerCallRecord>{})) {
    if (!call.certificate) continue;
    ++named;
    const std::string& file = *call.certificate;
    named_files.insert(file);
    std::string problem;
    const double t = call.t;
    const std::optional<std::size_t> row = row_at(trace, t);
    if (!row) problem = fmt::format("its planner call's time {} is no row of the trace", t);
    const TubeCertificate* read = nullptr;
    if (problem.empty()) {
      const Loaded& l = load(file);
      problem = l.error;
      read = &l.certificate;
    }
    if (problem.empty() && call.robots != read->request.moving) {
      problem = fmt::format("its planner call names robots {}, the certificate moves {}",
                            nlohmann::json(call.robots).dump(), nlohmann::json(read->request.moving).dump());
    }
    if (problem.empty()) problem = tie_to_run(*read, prepared, funnel, trace, *row);
    if (problem.empty()) {
      ++tied;
    } else {
      add("certificate " + file, false, problem);
    }
  }
  const std::multiset<std::string> listed(summary.certificates.begin(), summary.certificates.end());
  add("certificates.tied", tied == named && named_files == listed,
      fmt::format("{} of {} certificates are of the robots where the trace has them when their planner call was made "
                  "({} named by calls{})",
                  tied, certificates, named,
                  named_files == listed ? ", each by one" : ", not each of the summary's certificates by one"));

  const std::vector<EscapeRows> segments = escape_rows(trace);
  const std::vector<const PlannerCallRecord*> calls = summary.executed_calls();
  const long claimed = summary.escapes;
  add("escapes.executed", segments.size() == calls.size() && static_cast<long>(segments.size()) == claimed,
      fmt::format("{} runs of escape rows in the trace, {} executed planner calls, {} escapes claimed", segments.size(),
                  calls.size(), claimed));
  const std::size_t pairs = std::min(segments.size(), calls.size());
  for (std::size_t j = 0; j < pairs; ++j) {
    const std::string claim = fmt::format("escape {}", j);
    const EscapeRows& s = segments[j];
    if (s.first == 0) {
      add(claim, false, "the trace starts in an escape");
      continue;
    }
    const std::size_t call_row = s.first - 1;
    const double t_call = calls[j]->t;
    const std::string file = calls[j]->certificate.value_or("");
    const Loaded& l = load(file);
    if (!l.error.empty()) {
      add(claim, false, l.error);
      continue;
    }
    const TubeCertificate& certificate = l.certificate;
    std::string problem;
    if (t_call != trace.t[call_row])
      problem = fmt::format("its planner call at t = {} is not the row before its escape rows (t = {})", t_call,
                            trace.t[call_row]);
    if (problem.empty() && !certificate.certified) problem = file + " is not certified";
    if (problem.empty()) problem = tie_to_run(certificate, prepared, funnel, trace, call_row);
    if (!problem.empty()) {
      add(claim, false, problem);
      continue;
    }
    ReplayEscape e{call_row, s.last,
                   escape_motion(certificate.request.path, certificate.request.moving, trace.x[call_row], t_call,
                                 prepared.scene.parameters.ppc.path_speed_m_s)};
    // It ends where the run ends escapes: at the path's end plus the settling time, with its escape_end event;
    // or earlier with the run (its timeout, its last row), with none.
    const double end = e.motion.end_s;
    const bool completed = std::fabs(trace.t[s.last] - end) <= 1e-9 * (1.0 + end);
    const bool last = s.last + 1 == trace.t.size();
    const bool cut_short = last && trace.t[s.last] < end;
    if (!completed && !cut_short) {
      add(claim, false, fmt::format("its escape rows end at t = {}, its timed path at t = {}", trace.t[s.last], end));
      continue;
    }
    const double timeout = prepared.scene.parameters.executive.timeout_s;
    const bool at_timeout = last && trace.t[s.last] >= timeout - 1e-9 * (1.0 + timeout);
    if (completed && !at_timeout && !has_event(events, EventType::kEscapeEnd, trace.t[s.last])) {
      add(claim, false, fmt::format("no escape_end event at t = {}", trace.t[s.last]));
      continue;
    }
    add(claim, true,
        fmt::format("{}: robots {} from t = {} to {}, certificate re-verified and tied to the trace", file,
                    nlohmann::json(certificate.request.moving).dump(), t_call, trace.t[s.last]));
    out.escapes.push_back(std::move(e));
  }
  return out;
}

}  // namespace certnav
