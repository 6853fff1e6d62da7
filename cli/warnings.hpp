#pragma once
// A world's warning (what the map import read but did not apply) on stderr, as build_world finds it.
// Not through progress(): --quiet silences progress, and a map used unrotated while RViz shows it
// rotated must still reach the person who picks the starts and goals.

#include <iostream>
#include <string>

namespace certnav::cli {

inline void print_warning(const std::string& warning) { std::cerr << "certnav: warning: " << warning << '\n'; }

}  // namespace certnav::cli
