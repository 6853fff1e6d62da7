#pragma once
// The decentralized potential-field policy of DESIGN §1.1–1.2 (paper §II-A1, eqs. 2–4), in the
// gradient form that corrects the printed equations.
//
//   β(d, y) = ϑ(d) = β̄ (1 − (1 − d/y)³) for 0 ≤ d ≤ y, β̄ for d ≥ y      (C²: ϑ'(y) = ϑ''(y) = 0)
//   d_ij = ‖x_i − x_j‖² − (r_i + r_j)² − σ,   d_ik = ‖x_i − o_k‖² − (r_i + r_ok)² − σ_o
//   b_ij = 1/β(d_ij, s̲),  b_ik = 1/β(d_ik, s̲_o)
//   Φ(x) = Σ_i [ (k_i/2)‖γ_i‖² + Σ_k b_ik ] + Σ_{i<j} b_ij          (each unordered pair once)
//   v_ri = −∇_{x_i} Φ,   e_vi = ẋ_i − v_ri
//   u_i = v̇_ri + v_ri − k_vi e_vi,   v̇_ri = Σ_j (∂v_ri/∂x_j) ẋ_j
// Departures from the printed paper: eq. 2's α_ij = ±1 (which makes robot i attracted by higher-index
// robots) is replaced by the gradient of Φ; eq. 3's "−v_ri" is "+v_ri", so that the cross terms of V̇
// cancel and V = Φ + ½Σ‖e_vi‖² satisfies V̇ = −Σ[‖v_ri‖² + k_vi‖e_vi‖² − e_viᵀ f_i].
// `ControlLaw::kPrinted` keeps the printed u_i = v̇_ri − v_ri − k_vi e_vi so that monitors can show it fails.
//
// v̇_r is evaluated exactly by forward-mode automatic differentiation: v_r is computed once with
// ceres::Jet<double, 1> positions x_j + ẋ_j·δ, whose derivative part is the directional derivative.
// Neighbours (d_ij < s̲) come from a sweep along x (lib's SweepOrder) and obstacle discs (d_ik < s̲_o)
// from a uniform grid, so one evaluation costs about O(N + neighbours) at fixed density. Constants 1/β̄
// of far pairs are dropped from Φ.

#include "certnav/lib/name_table.hpp"
#include "certnav/lib/parameters.hpp"
#include "certnav/lib/types.hpp"

#include <memory>
#include <vector>

namespace certnav {

enum class ControlLaw { kCorrected, kPrinted };
/// \brief The laws by name: "corrected" (DESIGN §1.2) and "printed" (the paper's eq. 3).
inline constexpr Named<ControlLaw> kControlLawNames[] = {{ControlLaw::kCorrected, "corrected"},
                                                         {ControlLaw::kPrinted, "printed"}};
constexpr std::string_view to_string(ControlLaw law) { return name_in<ControlLaw>(kControlLawNames, law); }
constexpr std::optional<ControlLaw> control_law_from_string(std::string_view text) {
  return value_in<ControlLaw>(kControlLawNames, text);
}

/// \brief The C² switch β(d, y) of DESIGN §1.1 and its first two derivatives in d.
struct SwitchValue {
  double value, first, second;
};
SwitchValue switch_beta(double d, double y, double beta_bar);

class FieldPolicy {
 public:
  FieldPolicy(const FieldParameters& parameters, std::vector<double> radii, std::vector<Vec2> goals,
              std::vector<Disc> obstacle_discs);
  ~FieldPolicy();
  FieldPolicy(FieldPolicy&&) noexcept;
  FieldPolicy& operator=(FieldPolicy&&) noexcept;

  [[nodiscard]] std::size_t size() const;

  /// \brief v_r(x) and its directional derivative v̇_r = Dv_r(x)[v].
  void reference_velocity(const std::vector<Vec2>& x, const std::vector<Vec2>& v, std::vector<Vec2>& v_ref,
                          std::vector<Vec2>& v_ref_dot) const;

  /// \brief The law at one state: u_i with the v_ri and v̇_ri it was made of (vectors reused across calls).
  struct Control {
    std::vector<Vec2> u, v_ref, v_ref_dot;
  };
  /// \brief u_i = v̇_ri + v_ri − k_vi e_vi (kPrinted: v̇_ri − v_ri − k_vi e_vi) for positions x and velocities v.
  void control(ControlLaw law, const std::vector<Vec2>& x, const std::vector<Vec2>& v, Control& out) const;
  /// \brief The same for the robots of `robots` alone (every robot's x and v given; the others' entries of
  /// `out` are left as they were): the law of a few robots among many, at O(robots × N). Up to the order in
  /// which a robot's barrier terms are summed, the same values as control().
  void control_of(ControlLaw law, const std::vector<std::size_t>& robots, const std::vector<Vec2>& x,
                  const std::vector<Vec2>& v, Control& out) const;

  /// \brief V = Φ(x) + ½ Σ_i ‖v_i − v_ri‖² (DESIGN §1.2), given v_r at x.
  [[nodiscard]] double lyapunov(const std::vector<Vec2>& x, const std::vector<Vec2>& v,
                                const std::vector<Vec2>& v_ref) const;

  /// \brief The bound of V̇ under ‖f_i‖ ≤ λ‖v_i‖: B = −Σ_i [‖v_ri‖² + (k_v/2)‖e_vi‖² − λ²‖v_i‖²/(2k_v)].
  [[nodiscard]] double lyapunov_rate_bound(const std::vector<Vec2>& v, const std::vector<Vec2>& v_ref,
                                           double lambda) const;

  /// \brief The same bound with the actual disturbances f_i instead of λ‖v_i‖ (what `certnav check` uses:
  /// the disturbance is deterministic from the seed): −Σ_i [‖v_ri‖² + (k_v/2)‖e_vi‖² − ‖f_i‖²/(2k_v)] ≥ V̇.
  [[nodiscard]] double lyapunov_rate_bound(const std::vector<Vec2>& v, const std::vector<Vec2>& v_ref,
                                           const std::vector<Vec2>& force) const;

  /// \brief Φ(x) (minus the constant 1/β̄ of every pair out of range).
  [[nodiscard]] double potential(const std::vector<Vec2>& x) const;

  /// \brief min over robot i's neighbours and discs in range of the margins d (s̲ or s̲_o when none):
  /// a continuous function that reaches 0 when a margin does (for the integrator's root finding).
  void min_margins(const std::vector<Vec2>& x, std::vector<double>& margin) const;

  [[nodiscard]] const FieldParameters& parameters() const;
  [[nodiscard]] const std::vector<double>& radii() const;
  [[nodiscard]] const std::vector<Vec2>& goals() const;
  [[nodiscard]] const std::vector<Disc>& obstacle_discs() const;

  /// \brief Every obstacle disc whose sensing range a robot anywhere in the box [lo, hi] can reach (a superset,
  /// from the grid the law looks its discs up in), sorted and without repeats.
  void discs_near_box(const Vec2& lo, const Vec2& hi, std::vector<int>& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// \brief Ceres's version (its Jet type differentiates the field here), for the run's library versions.
const char* ceres_version();

}  // namespace certnav
