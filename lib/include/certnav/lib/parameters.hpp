#pragma once
// Every tunable of the method (DESIGN.md §1–2), one plain struct per module with the paper's defaults.
// Units are in the field names. parameters_from_json / parameters_to_json are the one place that maps
// them to and from the scene file's "parameters" object (docs/scene-format.md lists them all).

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace certnav {

class JsonObjectReader;

/// \brief Potential-field policy of DESIGN §1.1–1.2 (paper §II-A1). Margins are on squared distances.
struct FieldParameters {
  /// k_i [1/s]: goal attraction gain. The paper's 0.01 (editions 1 and 2 of the defaults) is a 100 s time
  /// constant: a robot 3 m from its goal closes 3 cm/s, and the makespan of the tight scenes was ~3× the
  /// centralized plan's. 0.3 (edition 3) is still 33× below k_velocity (the velocity loop stays the faster),
  /// and the Lyapunov bound of DESIGN §1.2 does not depend on k.
  double k_goal = 0.3;
  /// c [m/s]: the goal pull's speed bound, 0 for none (the paper's; editions 1 and 2). With c > 0 the goal term
  /// of Φ is (c²/k)(√(1 + (k‖γ‖/c)²) − 1): (k/2)‖γ‖² near the goal, so the goal is the same equilibrium with
  /// the same gain, and its pull k‖γ‖/√(1 + (k‖γ‖/c)²) < c far from it, so that a large k brings robots in
  /// without driving them across a floor plan at k × its size. 0.5 m/s (edition 3): the certified escapes'
  /// own peak speed (ppc.path_speed_m_s). At 1 m/s the tight scenes' makespan was 1.03× the centralized plan's
  /// (1.22× here), but robots meeting barriers that fast left rows `certnav check` could not prove (Stata, 15).
  double goal_speed_m_s = 0.5;
  double k_velocity = 10.0;  ///< k_vi [1/s]: velocity-error gain (paper default 10).
  double beta_bar = 1.0;     ///< β̄ [m²]: saturation value of the switch ϑ.
  // The paper gives no values for σ, σ_o, s̲, s̲_o. These keep the goals of scenes that satisfy the
  // paper's separation (ν = ν_o = 0.1 m, discs within ε = 0.05 m of the walls) outside every barrier's
  // range, so that the goals are equilibria of the field (paper §II-A1), and σ̃_o, hence MinClearance,
  // of a few millimetres.
  double sigma_m2 = 0.01;             ///< σ [m²]: robot–robot margin in d_ij. Too low means unsafe.
  double sigma_o_m2 = 0.01;           ///< σ_o [m²]: robot–obstacle-disc margin in d_ik.
  double sensing_m2 = 0.05;           ///< s̲ [m²]: d_ij beyond which robots ignore each other.
  double sensing_obstacle_m2 = 0.02;  ///< s̲_o [m²]: d_ik beyond which a robot ignores a disc.
};

/// \brief Prescribed Performance path tracking of DESIGN §1.3 (paper eqs. 7–8).
struct PpcParameters {
  double k = 0.5;                  ///< k [1/s]: funnel gain (paper default 0.5).
  double k_v = 0.5;                ///< k_v [1/s]: velocity-error gain (paper default 0.5).
  double rho_m = 0.0;              ///< ρ [m] per component; 0 = choose from σ̃, σ̃_o (DESIGN §1.4).
  double rho_safety_factor = 0.9;  ///< ρ = factor · largest ρ that DESIGN §1.4 allows, in (0, 1).
  double path_speed_m_s = 0.5;     ///< peak speed of the rest-to-rest timing of escape segments.
  double max_step_s = 0.05;        ///< integrator step cap during escapes (millimetre funnels; 0.5 s failed).
  /// STRESS, for testing the monitors and `certnav falsify` only: the law tracks in a funnel this many times
  /// wider than the certified ρ, while the certificate (τ = √2ρ), the funnel's root functions and the funnel
  /// monitor keep ρ — at > 1 a deliberately unsound controller that may leave the certified tube. Written to
  /// scene.resolved.json only when ≠ 1.
  double stress_funnel_factor = 1.0;
};

/// \brief One term a cos(ωt) + b sin(ωt) of a robot's "harmonic" disturbance (a, b in 1/s; ω = 0: a constant).
struct DisturbanceHarmonic {
  double omega_rad_s = 0.0;
  double a_x = 0.0, a_y = 0.0;
  double b_x = 0.0, b_y = 0.0;
};

/// \brief Disturbance f_i of paper eq. 1 (the simulator's truth; controllers never read it).
struct DisturbanceParameters {
  std::string model = "sinusoidal";  ///< "none", "sinusoidal": f = A‖v‖ sin(ωt+φ)[q, p]ᵀ, or "harmonic" (below).
  double amplitude_max = 0.5;        ///< upper bound of A_i [1/s]; ‖f_i‖ ≤ A_i‖v_i‖ ≤ λ‖v_i‖.
  double omega_min_rad_s = 0.5;      ///< ω_i drawn uniformly in [omega_min, omega_max].
  double omega_max_rad_s = 2.0;
  double lambda = 0.5;  ///< λ [1/s]: the assumed bound ‖f_i‖ ≤ λ‖v_i‖ the monitors check.
  /// "harmonic": robot i's terms (none past the list's end). f_i = ‖v_i‖ sat_A(Σ_k a_k cos ω_k t + b_k sin ω_k t)
  /// with sat_A(h) = h min(1, A/‖h‖) and A = amplitude_max: explicit coefficients instead of seeded draws
  /// (`certnav falsify` searches them), and ‖f_i‖ ≤ A‖v_i‖ by construction.
  std::vector<std::vector<DisturbanceHarmonic>> harmonics;
};

/// \brief The plant as the simulator integrates it (the truth; controllers never read it).
struct PlantParameters {
  /// g_i of ẍ_i = g_i u_i + f_i per robot (robots past the list's end: 1), a bounded input-gain mismatch
  /// outside the paper's model (`certnav falsify --gain-mismatch` searches it). Written only when given.
  std::vector<double> input_gain;
};

/// \brief SUNDIALS CVODE settings (error control).
struct IntegratorParameters {
  std::string solver =
      "bdf-spgmr";          ///< "bdf-spgmr" (matrix-free, stiff-capable, scales to 100 robots), "bdf-dense" or "adams".
  double rtol = 1e-9;       ///< relative tolerance: rows ~1e-7 m off a solution on maps 100 m from their origin,
                            ///< which `certnav check` can prove (at 1e-8 a slow robot's rows drifted 1e-5 m there:
                            ///< Stata's basement; 1e-6 let ~1e-4 m of error per step and Lyapunov violations near
                            ///< steep barriers). The defaults' edition 1 has 1e-8 (default_parameters).
  double atol = 1e-8;       ///< absolute tolerance (10 nm, 10 nm/s): 1e-6 let V rise ~1e-4 near steep barriers.
  double max_step_s = 0.5;  ///< largest internal step [s].
  double max_steps = 5e6;   ///< more accepted steps than this ends the run as integrator_failure.
};

/// \brief The hybrid executive of DESIGN §2 (paper Alg. 1–2).
struct ExecutiveParameters {
  double goal_tolerance_m = 0.05;    ///< arrival: ‖γ_i‖ ≤ tolerance.
  double deadlock_speed_m_s = 0.01;  ///< δ: deadlock when every speed is below δ ...
  double deadlock_dwell_s = 1.0;     ///< ... for this long (so the start at rest is not a deadlock).
  double progress_window_s = 20.0;   ///< or: no unarrived robot got closer to its goal ...
  double progress_min_m = 0.05;      ///< ... by this much within the window (robots creeping along walls).
  double stall_window_s = 4.0;       ///< the hybrid's portfolio only: rule (b) predicted from this last stretch of
                                     ///< the goal distances (DESIGN §2; deadlock_detector.hpp); 0 = not predicted.
  double timeout_s = 3000.0;         ///< total simulated-time budget of a run (k_goal = 0.01 is a 100 s time constant).
  double planner_initial_robots = 1;       ///< NRobMP at the first call (paper: 1).
  double planner_initial_timeout_s = 2.0;  ///< MPTimeout at the first call (paper: 2 s).
  double planning_budget_s = 120.0;   ///< wall-clock planning time a run may spend in all; then it ends as a timeout.
  double max_escapes = 50;            ///< escapes a run may execute; then it ends as a timeout (event escape_cap).
  double est_iterations_per_s = 1e5;  ///< EST's deterministic budget: MPTimeout × this many iterations (measured
                                      ///< 0.7–2e5 per second on 1–2-robot subsets here; 2e4 starved Willow's escapes).
  double est_range_m = 3.0;  ///< EST range of the escapes [m]; 0 = OMPL's default (0.2 × space extent: 18 m
                             ///< on a 90 m floor).
  double est_min_step_fraction = 1.0 / 12.0;  ///< escapes' near samples within a log-uniform radius in [this × range,
                                              ///< range]: 0.25–3 m, long detours and centimetre gaps alike.
  double centralized_range_m =
      3.0;                    ///< EST / RRT-Connect range of the centralized baseline [m], tuned for it (DESIGN §2).
  double route_cell_m = 0.1;  ///< cell of the grid on which the arrived robots in a stuck robot's way are found
                              ///< (planner/route_blockers.hpp); 0 = the Euclidean order only.
  double concurrent_escapes =
      32;  ///< at most this many escapes apart from each other run at once, joined in one
           ///< certified path (the portfolio; planner/concurrent_escape.hpp); 1 = one at a time.
};

/// \brief Certified disc approximation of the obstacles (DESIGN §1.5).
struct ApproxParameters {
  /// The range of ε, the scene's and the command line's alike.
  static constexpr double kMinEpsilon_m = 1e-6;
  static constexpr double kMaxEpsilon_m = 10.0;
  double epsilon_m = 0.05;        ///< target one-sided Hausdorff error ε of the disc cover.
  double max_disc_depth_m = 1.0;  ///< deepest disc centre tried inside an obstacle [m] (caps r_k, keeps σ̃_o up).
};

/// \brief The paper's separation assumptions on goals (§II): ‖g_i−g_j‖ > r_i+r_j+ν, dist(g_i,O) > r_i+ν_o.
struct AssumptionParameters {
  double nu_m = 0.1;    ///< ν [m].
  double nu_o_m = 0.1;  ///< ν_o [m].
};

/// \brief All parameters of a run.
struct Parameters {
  FieldParameters field;
  PpcParameters ppc;
  DisturbanceParameters disturbance;
  PlantParameters plant;
  IntegratorParameters integrator;
  ExecutiveParameters executive;
  ApproxParameters approx;
  AssumptionParameters assumptions;
};

/// \brief The defaults' editions: the values a scene's absent fields take. A run records the edition it was
/// resolved with (manifest.json's invocation.parameter_defaults), so that `certnav check` re-resolves its scene,
/// and `--rerun` runs it again, with the defaults it was made with.
///   1: integrator.rtol = 1e-8, field.k_goal = 0.01, no goal speed bound: the paper's gains (every run
///      recorded before edition 2; manifests without the field);
///   2: as 1 with integrator.rtol = 1e-9;
///   3: as 2 with field.k_goal = 0.3 and field.goal_speed_m_s = 0.5 (the members' initial values above).
constexpr int kParameterDefaults = 3;
/// \brief The defaults of `edition` (1 to kParameterDefaults; std::invalid_argument otherwise).
Parameters default_parameters(int edition = kParameterDefaults);
/// \brief The edition a record's parameters (scene.resolved.json, summary.json) are read with: a record writes
/// every value but those at their neutral value (parameters.cpp's `omitted_at`: a field added after records
/// were written, such as field.goal_speed_m_s = 0), and edition 1 has each of those at it.
constexpr int kRecordDefaults = 1;
inline Parameters record_defaults() { return default_parameters(kRecordDefaults); }
/// \brief Whether `edition` is one default_parameters knows.
constexpr bool is_parameter_defaults(int edition) { return edition >= 1 && edition <= kParameterDefaults; }
/// \brief `edition` when default_parameters knows it; else an InputError naming `file` and `field` (the one
/// message of the command line's --parameter-defaults and the manifest's invocation.parameter_defaults).
int checked_parameter_defaults(int edition, const std::string& file, const std::string& field);

/// \brief Reads the "parameters" object; absent fields keep `defaults`, unknown ones are errors.
Parameters parameters_from_json(JsonObjectReader& reader, const Parameters& defaults = default_parameters());

/// \brief How a writer treats a knob at its neutral value (parameters.cpp's `omitted_at`).
enum class NeutralValues {
  kOmitted,  ///< left out: records (scene.resolved.json, summary.json), read with record_defaults(), which
             ///< has each at its neutral value
  kWritten,  ///< written: scene files to be read again as input, at the edition a run asks for, whose
             ///< default may differ (field.goal_speed_m_s is 0.5 at edition 3, its neutral value 0)
};
/// \brief Every parameter value, grouped as in the scene file (neutral values as `neutral` says).
nlohmann::json parameters_to_json(const Parameters& parameters, NeutralValues neutral = NeutralValues::kOmitted);

}  // namespace certnav
