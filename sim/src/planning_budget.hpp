#pragma once
// The run's planning budget (executive.planning_budget_s), kept in one place: every escape attempt charges
// its planning time here — a planner call its own measure, other planning work (route searches, the
// deadlock's clusters) the wall time a Stopwatch took — and asks here whether the budget is spent. The
// charged total is the run record's planning_time_s. Wall clock: the total differs run to run; what the
// budget decides binds only where a run plans for that long.

#include <chrono>

namespace certnav {

class PlanningBudget {
 public:
  explicit PlanningBudget(double budget_s) : budget_s_(budget_s) {}

  /// \brief The planning time charged so far (s).
  [[nodiscard]] double spent_s() const { return spent_s_; }
  /// \brief The planning time left (s); zero or less once spent.
  [[nodiscard]] double remaining_s() const { return budget_s_ - spent_s_; }
  /// \brief Whether the whole budget is charged.
  [[nodiscard]] bool spent() const { return spent_s_ >= budget_s_; }

  /// \brief Charges a planner call's own measure of its time (EscapePlan::planning_time_s).
  void charge(double seconds) { spent_s_ += seconds; }

  /// \brief Times planning work that is not one planner call. `stop()` charges the wall time since the
  /// start, in place of whatever the work charged meanwhile (the route searches made for the clusters are
  /// in the clusters' time, not counted twice).
  class Stopwatch {
   public:
    explicit Stopwatch(PlanningBudget& budget) : budget_(budget), spent_at_start_s_(budget.spent_s_) {}
    /// \brief Charges the time since the start and returns it (s).
    double stop() {
      const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      budget_.spent_s_ = spent_at_start_s_ + elapsed_s;
      return elapsed_s;
    }

   private:
    PlanningBudget& budget_;
    double spent_at_start_s_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  };
  [[nodiscard]] Stopwatch start() { return Stopwatch(*this); }

 private:
  double budget_s_;
  double spent_s_ = 0.0;
};

}  // namespace certnav
