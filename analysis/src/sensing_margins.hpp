#pragma once
// The sensing margins of the field law (DESIGN §1.1), where its barriers switch on: d − s̲ of a robot pair and
// d_o − s̲_o of a robot and an obstacle disc. The law is only C⁰ in time where one changes sign (β is C²), so
// the closed-loop proof puts a knot there (trace_faithfulness.cpp).

#include "certnav/lib/field_policy.hpp"
#include "certnav/lib/types.hpp"

#include <cstddef>
#include <vector>

namespace certnav {

/// \brief One sensing margin: robot i against robot j (disc < 0) or against obstacle disc `disc`.
struct SensingPair {
  std::size_t i = 0, j = 0;
  int disc = -1;
};

class SensingMargins {
 public:
  explicit SensingMargins(const FieldPolicy& policy) : policy_(policy) {}

  /// \brief Every robot pair, and every robot with each disc near the box of its positions in two states, in
  /// an order that depends on those two states alone.
  [[nodiscard]] std::vector<SensingPair> pairs(const std::vector<Vec2>& a, const std::vector<Vec2>& b) const;

  /// \brief d − s̲ (robots) or d_o − s̲_o (a disc) of one pair at positions x [m²]: negative inside the range.
  [[nodiscard]] double margin(const SensingPair& pair, const std::vector<Vec2>& x) const;

 private:
  const FieldPolicy& policy_;
};

}  // namespace certnav
