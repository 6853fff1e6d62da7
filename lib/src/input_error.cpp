#include "certnav/lib/input_error.hpp"

#include <utility>

namespace certnav {
namespace {
std::string compose(const std::string& file, const std::string& field, const std::string& expected,
                    const std::string& got) {
  std::string message = file + ": " + field + ": expected " + expected;
  if (!got.empty()) message += ", got " + got;
  return message;
}
}  // namespace

InputError::InputError(std::string file, std::string field, std::string expected, std::string got)
    : std::runtime_error(compose(file, field, expected, got)),
      file_(std::move(file)),
      field_(std::move(field)),
      expected_(std::move(expected)) {}

}  // namespace certnav
