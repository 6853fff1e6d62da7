#include "certnav/lib/file_digest.hpp"

#include <openssl/crypto.h>
#include <openssl/evp.h>

#include <array>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>

namespace certnav {

namespace {
// OpenSSL initialises itself at its first use and keeps some of that in the initialising thread's
// storage. First used on a worker of a pool that outlives main (the bench's TBB workers), that storage
// is never released and LeakSanitizer reports it; so initialise it when the library is loaded, on the
// loading thread.
[[maybe_unused]] const bool g_openssl_initialised = OPENSSL_init_crypto(OPENSSL_INIT_LOAD_CONFIG, nullptr) == 1;
}  // namespace

std::string sha256_hex(std::string_view bytes) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest.data(), &length, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256 failed (OpenSSL EVP_Digest)");
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int k = 0; k < length; ++k) {
    hex += kHex[digest[k] >> 4U];
    hex += kHex[digest[k] & 0xfU];
  }
  return hex;
}

std::optional<std::string> file_sha256(const std::filesystem::path& file) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) return std::nullopt;  // (a FIFO would block the read)
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) return std::nullopt;
  return sha256_hex(bytes);
}

}  // namespace certnav
