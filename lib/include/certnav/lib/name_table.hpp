#pragma once
// One name table per enumeration: the names a user types on the command line, a scene or a run record
// carries, and the Python module passes, each spelled in exactly one place. Every `to_string` and
// `..._from_string` of an enumeration reads its table, and so do the command line's option checks.

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace certnav {

template <typename Enum>
struct Named {
  Enum value;
  std::string_view name;
};

/// \brief The name of `value` in `table` ("?" if the table lacks it, which a test of each table rules out).
template <typename Enum>
constexpr std::string_view name_in(std::span<const Named<Enum>> table, Enum value) {
  for (const Named<Enum>& n : table) {
    if (n.value == value) return n.name;
  }
  return "?";
}

/// \brief The value named `text` in `table`, if any.
template <typename Enum>
constexpr std::optional<Enum> value_in(std::span<const Named<Enum>> table, std::string_view text) {
  for (const Named<Enum>& n : table) {
    if (n.name == text) return n.value;
  }
  return std::nullopt;
}

/// \brief "a, b or c": the table's names for an error message or a help text.
template <typename Enum>
std::string alternatives_in(std::span<const Named<Enum>> table) {
  std::string out;
  for (std::size_t k = 0; k < table.size(); ++k) {
    if (k > 0) out += k + 1 == table.size() ? " or " : ", ";
    out += table[k].name;
  }
  return out;
}

}  // namespace certnav
