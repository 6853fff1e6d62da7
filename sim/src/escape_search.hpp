#pragma once
// The paper's Alg. 2 (DESIGN §2 steps 2–3) and the escape portfolio before it: on a deadlock, the
// attempts of escape_attempts(strategy) in order, through one seam (escape_context.hpp), every plan
// certified against the MinClearance tube with exact arithmetic before it may run; the first certified
// plan is executed. Also the centralized baseline (one call for all robots from the starts). Owns the
// attempts' EscapeContext (the run's planning budget, the floor plan's route grids), the run's escape cap
// and the record of every planner call and certificate.

#include "certnav/analysis/run_record.hpp"
#include "certnav/lib/closed_loop.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "certnav/planner/escape_planner.hpp"
#include "certnav/sim/simulation.hpp"

#include "escape_context.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace certnav {

class EscapeSearch {
 public:
  using Progress = std::function<void(const std::string&)>;
  /// \param routes judge approximate escapes by route distance and move blockers first (the hybrid
  /// method; the centralized baseline keeps the Euclidean judgement).
  /// \throws InputError when executive.route_cell_m would need an unreasonably large grid.
  /// \param strategy the planner of Alg. 2's subsets, and whether the portfolio's attempts come first.
  EscapeSearch(const PreparedScene& prepared, Funnel funnel, bool routes, std::uint64_t seed,
               std::vector<MonitorEvent>& events, Progress say, EscapeStrategy strategy = {});

  /// \brief Alg. 2 at a deadlock at time t with the robots at x: the escape to run, or none.
  std::optional<EscapeMotion> after_deadlock(double t, const std::vector<Vec2>& x);
  /// \brief The centralized baseline: one planner call for every robot, the planning budget its cap.
  std::optional<EscapeMotion> for_all_robots(double t, const std::vector<Vec2>& x, PlannerAlgorithm algorithm);

  [[nodiscard]] bool planning_exhausted() const { return planning_exhausted_; }
  [[nodiscard]] bool escapes_exhausted() const { return escapes_exhausted_; }
  [[nodiscard]] const ExecutiveRecord& record() const { return record_; }
  ExecutiveRecord take_record() { return std::move(record_); }

 private:
  /// An attempt's calls and certificates into the record; its escape, when it found one, executed from
  /// where the robots stand.
  std::optional<EscapeMotion> take(AttemptResult result, const std::vector<Vec2>& x);
  /// The escape of the certified call `call` of the record: marked executed, counted, timed from x.
  EscapeMotion execute(std::size_t call, const std::vector<Vec2>& x);
  // OMPL's seed sequence starts from the run's seed before the run's first planner (seed_planner).
  void seed_planner_once();

  EscapeContext context_;
  std::uint64_t seed_;
  std::vector<MonitorEvent>& events_;
  ExecutiveRecord record_;
  bool planning_exhausted_ = false;  // the run's planning budget (executive.planning_budget_s) is spent
  bool escapes_exhausted_ = false;   // the run executed executive.max_escapes escapes
  bool planner_seeded_ = false;
};

}  // namespace certnav
