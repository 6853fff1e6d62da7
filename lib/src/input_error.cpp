#include "certnav/lib/input_error.hpp"

#include <system_error>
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

std::string cannot_be_opened(int error_number) {
  if (error_number == 0) return "cannot be opened";
  // (generic_category's message is strerror's text, without strerror's shared buffer)
  return "cannot be opened: " + std::error_code(error_number, std::generic_category()).message();
}

}  // namespace certnav
