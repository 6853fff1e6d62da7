#pragma once
// The one error type for bad user input. Only the command line maps it to exit code 2.

#include <stdexcept>
#include <string>

namespace certnav {

/// \brief Bad input: names the file, the field and what was expected; exit code 2 on the command line.
///
/// what() reads "FILE: FIELD: expected EXPECTED[, got GOT]".
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string expected, std::string got = {});

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& field() const { return field_; }
  [[nodiscard]] const std::string& expected() const { return expected_; }

 private:
  std::string file_;
  std::string field_;
  std::string expected_;
};

/// \brief "cannot be opened: REASON" for a file whose opening failed with `error_number`, the errno the
/// failed open left ("No such file or directory", "Permission denied", "Not a directory"); "cannot be
/// opened" alone for 0. Capture errno right after the open: any later call may change it.
std::string cannot_be_opened(int error_number);

}  // namespace certnav
