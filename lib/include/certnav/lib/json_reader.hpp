#pragma once
// Typed, path-tracking access to a parsed JSON document, so that every error names the file, the
// field (as a JSON path such as robots[2].radius_m) and what was expected.

#include "certnav/lib/types.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>

namespace certnav {

/// \brief What any JSON or YAML input may be: nlohmann's and yaml-cpp's parsers recurse once per level,
/// so a deeply nested document (100 000 '[' in 200 kB) would exhaust the stack; certnav's documents
/// nest a few levels deep.
struct DocumentLimits {
  static constexpr std::size_t kMaxDepth = 256;
  static constexpr std::size_t kMaxFileBytes = 256UL << 20;  ///< a whole file (scene, certificate, summary)
  static constexpr std::size_t kMaxLineBytes = 16UL << 20;   ///< one line of a .jsonl file
};

/// \brief Throws an InputError naming `source` when `text` nests brackets deeper than the limit (or is
/// larger than `max_bytes`). JSON strings are skipped; with `quoted_strings` false (YAML), every
/// bracket counts, which can only refuse more.
void check_nesting(std::string_view text, const std::string& source, std::size_t max_bytes, bool quoted_strings = true);

/// \brief Parses JSON text from `source` (a file, or FILE:LINE) within DocumentLimits; a syntax error
/// becomes an InputError with line and column.
nlohmann::json parse_json_text(std::string_view text, const std::string& source,
                               std::size_t max_bytes = DocumentLimits::kMaxFileBytes);

/// \brief Parses a whole JSON file within DocumentLimits (the size is checked before it is read).
nlohmann::json parse_json_file(const std::string& path);

/// \brief Reads the members of one JSON object. Every member read is remembered, and finish()
/// rejects the ones never read, so a mistyped key is an error rather than silently ignored. Every key
/// asked for (read, or tested with has() or null()) is a known one: an unknown key is named with the
/// nearest known key (lib's nearest_name), and a required key that is missing beside an unknown key
/// near it is reported as that key misspelt ("raduis_m" for "radius_m").
class JsonObjectReader {
 public:
  /// \pre `value` outlives the reader.
  JsonObjectReader(const nlohmann::json& value, std::string file, std::string path);

  [[nodiscard]] bool has(const std::string& key) const;
  /// \brief True when the member is present and null (it then counts as read).
  bool null(const std::string& key);
  /// \brief A finite number.
  double number(const std::string& key);
  /// \brief A finite number > 0.
  double positive(const std::string& key);
  /// \brief A finite number in [lo, hi].
  double number_in(const std::string& key, double lo, double hi);
  /// \brief An integer in [lo, hi].
  long integer_in(const std::string& key, long lo, long hi);
  /// \brief A non-negative integer (a seed: the whole 64-bit range).
  std::uint64_t unsigned_integer(const std::string& key);
  bool boolean(const std::string& key);
  std::string string(const std::string& key);
  /// \brief A point given as [x, y] with finite coordinates.
  Vec2 point(const std::string& key);
  /// \brief A position in the world: a point whose coordinates lie within ±WorldLimits::kMaxCoordinate_m.
  Vec2 position(const std::string& key);
  /// \brief A ring: an array of at least three positions.
  Ring ring(const std::string& key);
  /// \brief A box given as {"min": [x, y], "max": [x, y]} (positions) with min < max componentwise.
  Box box(const std::string& key);
  /// \brief This object as such a box: its "min" and "max", then finish() (so the caller reads any other
  /// member it allows first).
  Box as_box();
  /// \brief A nested object.
  JsonObjectReader object(const std::string& key);
  /// \brief The member as it is (it must be present), for a reader that checks its type itself.
  const nlohmann::json& value(const std::string& key) { return required(key); }
  /// \brief A nested array (checked to be one); elements are read with element_path().
  const nlohmann::json& array(const std::string& key);
  [[nodiscard]] std::string element_path(const std::string& key, std::size_t index) const;

  /// \brief Fails on any member that was never read.
  void finish() const;
  /// \brief Throws for `key`, which this object lacks: an InputError naming an unknown member near `key`
  /// as its misspelling, else one naming `key` with `expected`.
  [[noreturn]] void missing(const std::string& key, const std::string& expected) const;

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::string field(const std::string& key) const;

  /// \brief Checks a JSON value is a finite [x, y] pair (shared by point() and ring()).
  static Vec2 to_point(const nlohmann::json& value, const std::string& file, const std::string& field);
  /// \brief to_point, within ±WorldLimits::kMaxCoordinate_m (shared by position(), ring() and box()).
  static Vec2 to_position(const nlohmann::json& value, const std::string& file, const std::string& field);

 private:
  const nlohmann::json& required(const std::string& key);

  const nlohmann::json& value_;
  std::string file_;
  std::string path_;
  std::set<std::string> read_;
  mutable std::set<std::string> asked_;  ///< every key has() was asked of: the names this object may hold
};

}  // namespace certnav
