#pragma once
// "Did you mean ...?" for a misspelt command or option: the nearest of the known names by edit distance.

#include <optional>
#include <string>
#include <vector>

namespace certnav::cli {

/// \brief The Levenshtein distance between a and b (insertions, deletions and substitutions of one character).
std::size_t edit_distance(const std::string& a, const std::string& b);

/// \brief The known name nearest to `typed`, if it is near enough to be a typo: at most a third of the
/// typed length away (at least 1, at most 3 edits), or a name `typed` is a prefix of or begins with.
std::optional<std::string> nearest_name(const std::string& typed, const std::vector<std::string>& known);

}  // namespace certnav::cli
