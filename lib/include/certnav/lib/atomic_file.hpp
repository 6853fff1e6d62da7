#pragma once
// Outputs are written atomically (DESIGN §5): to a temporary name in the same folder, flushed, then
// renamed over the target, so a killed run never leaves a half-written file.

#include <filesystem>
#include <string_view>

namespace certnav {

/// \brief Writes `content` to `path` atomically; creates missing parent folders.
/// \throws std::runtime_error naming the path when the disk refuses (full, read-only, ...).
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace certnav
