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

}  // namespace certnav
