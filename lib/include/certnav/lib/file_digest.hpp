#pragma once
// SHA-256 digests (OpenSSL's libcrypto, included only in lib/src/file_digest.cpp) that tie a run
// directory to the exact bytes of its inputs and outputs (the run manifest).

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace certnav {

/// \brief The SHA-256 of `bytes`, as 64 lowercase hex digits.
std::string sha256_hex(std::string_view bytes);

/// \brief The SHA-256 of a file's bytes, or nothing when it cannot be read.
std::optional<std::string> file_sha256(const std::filesystem::path& file);

}  // namespace certnav
