#pragma once
// How many threads a command's default uses: the cores the machine reports, at least one (the standard lets
// std::thread::hardware_concurrency() answer 0 where it cannot tell).

#include <algorithm>
#include <thread>

namespace certnav {

[[nodiscard]] inline unsigned available_cores() { return std::max(1U, std::thread::hardware_concurrency()); }

}  // namespace certnav
