#pragma once
// A world's warning (what the map import read but did not apply) on stderr, as build_world finds it.
// Not through progress(): --quiet silences progress, and a map used unrotated while RViz shows it
// rotated must still reach the person who picks the starts and goals.

#include <iostream>
#include <string>

namespace certnav {
struct Scene;
}

namespace certnav::cli {

inline void print_warning(const std::string& warning) { std::cerr << "certnav: warning: " << warning << '\n'; }

/// \brief The warnings of `scene`'s world, each once, for a command that runs the scene only in child
/// processes, whose own warnings nobody sees (bench, falsify): a map's header warnings, or a polygon
/// scene's open workspace edge. Its robots are not checked here: the runs check the ones they keep.
void print_scene_warnings(const Scene& scene);

}  // namespace certnav::cli
