#pragma once
// "Did you mean ...?" for a misspelt name: the nearest of the known names by edit distance. The command
// line asks it of a command or an option, JsonObjectReader of a key in a scene or any other document.

#include <optional>
#include <string>
#include <vector>

namespace certnav {

/// \brief The Levenshtein distance between a and b (insertions, deletions and substitutions of one character).
std::size_t edit_distance(const std::string& a, const std::string& b);

/// \brief The known name nearest to `typed`, if it is near enough to be a typo: at most a third of the
/// typed length away (at least 1, at most 3 edits), or a name `typed` is a prefix of or begins with.
std::optional<std::string> nearest_name(const std::string& typed, const std::vector<std::string>& known);

}  // namespace certnav
