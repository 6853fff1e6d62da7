#include "certnav/lib/json_reader.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/nearest_name.hpp"
#include "certnav/lib/world_limits.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

namespace certnav {
namespace {

std::string describe(const nlohmann::json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return std::string(value.type_name()) + " " + text;
}

// Line and column (1-based) of a byte offset, for syntax errors.
std::pair<std::size_t, std::size_t> line_column(const std::string& text, std::size_t byte) {
  std::size_t line = 1;
  std::size_t column = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

// The parser callback that refuses a key repeated in its object, at any depth. JSON leaves a repeated
// name's meaning open and nlohmann keeps the last one, so a summary saying "status" twice would be read as
// whichever came last; every document certnav reads comes through parse_json_text and so through this.
// It follows the parse's nesting to name the key by its path (robots[2].name).
class UniqueKeys {
 public:
  explicit UniqueKeys(const std::string& source) : source_(source) {}

  bool operator()(int /*depth*/, nlohmann::json::parse_event_t event, const nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        element();
        frames_.push_back({event == Event::object_start, 0, {}, {}});
        break;
      case Event::object_end:
      case Event::array_end:
        frames_.pop_back();
        break;
      case Event::key: {
        Frame& object = frames_.back();
        object.key = parsed.get<std::string>();
        if (!object.keys.insert(object.key).second) {
          throw InputError(source_, path(), "each key once in its object", "\"" + object.key + "\" a second time");
        }
        break;
      }
      case Event::value:
        element();
        break;
    }
    return true;  // keep everything: the document is the parse's, unchanged
  }

 private:
  struct Frame {
    bool object;
    std::size_t elements;  // an array's elements begun so far
    std::string key;       // an object's current key
    std::set<std::string> keys;
  };

  // A value (or a nested object or array) begins: the next element of an enclosing array.
  void element() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().elements;
  }

  // The path of the current key: each enclosing object's key and array's index, outermost first.
  [[nodiscard]] std::string path() const {
    std::string out;
    for (const Frame& f : frames_) {
      if (f.object) {
        out += (out.empty() ? "" : ".") + f.key;
      } else {
        out += "[" + std::to_string(f.elements - 1) + "]";
      }
    }
    return out;
  }

  const std::string& source_;
  std::vector<Frame> frames_;
};

}  // namespace

void check_nesting(std::string_view text, const std::string& source, std::size_t max_bytes, bool quoted_strings) {
  if (text.size() > max_bytes) {
    throw InputError(source, "(size)", "at most " + std::to_string(max_bytes) + " bytes",
                     std::to_string(text.size()) + " bytes");
  }
  std::size_t depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"' && quoted_strings) {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > DocumentLimits::kMaxDepth) {
        const auto [line, column] = line_column(std::string(text.substr(0, i + 1)), i);
        throw InputError(source, "(nesting) line " + std::to_string(line) + " column " + std::to_string(column),
                         "at most " + std::to_string(DocumentLimits::kMaxDepth) + " nested arrays and objects",
                         "deeper nesting");
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

nlohmann::json parse_json_text(std::string_view text, const std::string& source, std::size_t max_bytes) {
  check_nesting(text, source, max_bytes);
  try {
    UniqueKeys keys(source);
    return nlohmann::json::parse(text, std::ref(keys));
  } catch (const nlohmann::json::parse_error& e) {
    const auto [line, column] = line_column(std::string(text), e.byte == 0 ? 0 : e.byte - 1);
    throw InputError(source, "(syntax) line " + std::to_string(line) + " column " + std::to_string(column),
                     "well-formed JSON", e.what());
  } catch (const nlohmann::json::exception& e) {
    // e.g. out_of_range 406: a number literal such as 1e999 that overflows a double.
    throw InputError(source, "(number)", "well-formed JSON with finite numbers", e.what());
  }
}

nlohmann::json parse_json_file(const std::string& path) {
  std::error_code ec;
  // (a FIFO or a device would block the read, a folder fail it obscurely: only a regular file is a document)
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw InputError(path, "(file)", "a regular JSON file", "not a regular file");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > DocumentLimits::kMaxFileBytes) {
    throw InputError(path, "(size)", "at most " + std::to_string(DocumentLimits::kMaxFileBytes) + " bytes",
                     std::to_string(size) + " bytes");
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    throw InputError(path, "(file)", "a readable JSON file", "it " + cannot_be_opened(error));
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_json_text(buffer.str(), path);
}

JsonObjectReader::JsonObjectReader(const nlohmann::json& value, std::string file, std::string path)
    : value_(value), file_(std::move(file)), path_(std::move(path)) {
  if (!value_.is_object()) {
    throw InputError(file_, path_.empty() ? "(document)" : path_, "an object", describe(value_));
  }
}

std::string JsonObjectReader::field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

std::string JsonObjectReader::element_path(const std::string& key, std::size_t index) const {
  return field(key) + "[" + std::to_string(index) + "]";
}

bool JsonObjectReader::has(const std::string& key) const {
  asked_.insert(key);
  return value_.contains(key);
}

bool JsonObjectReader::null(const std::string& key) {
  asked_.insert(key);
  if (!value_.contains(key) || !value_.at(key).is_null()) return false;
  read_.insert(key);
  return true;
}

const nlohmann::json& JsonObjectReader::required(const std::string& key) {
  read_.insert(key);
  if (!value_.contains(key)) missing(key, "a value (the field is missing)");
  return value_.at(key);
}

void JsonObjectReader::missing(const std::string& key, const std::string& expected) const {
  // A member no one has asked for that is near the missing key is that key misspelt: say so, rather than
  // only that the key is missing (which would leave the misspelt one unexplained).
  for (const auto& [member, unused] : value_.items()) {
    if (read_.count(member) != 0 || asked_.count(member) != 0) continue;
    if (nearest_name(member, {key})) {
      throw InputError(
          file_, field(member), "a known field",
          fmt::format("unknown key \"{}\" (did you mean \"{}\"? it is required and missing)", member, key));
    }
  }
  throw InputError(file_, field(key), expected);
}

double JsonObjectReader::number(const std::string& key) {
  const auto& v = required(key);
  if (!v.is_number()) throw InputError(file_, field(key), "a number", describe(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw InputError(file_, field(key), "a finite number", describe(v));
  return x;
}

double JsonObjectReader::positive(const std::string& key) {
  const double x = number(key);
  if (!(x > 0.0)) throw InputError(file_, field(key), "a number > 0", std::to_string(x));
  return x;
}

double JsonObjectReader::number_in(const std::string& key, double lo, double hi) {
  const double x = number(key);
  if (x < lo || x > hi) {
    std::ostringstream range;
    range << "a number in [" << lo << ", " << hi << "]";
    throw InputError(file_, field(key), range.str(), std::to_string(x));
  }
  return x;
}

long JsonObjectReader::integer_in(const std::string& key, long lo, long hi) {
  const auto& v = required(key);
  if (!v.is_number_integer()) throw InputError(file_, field(key), "an integer", describe(v));
  const long x = v.get<long>();
  if (x < lo || x > hi) {
    throw InputError(file_, field(key), "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
                     std::to_string(x));
  }
  return x;
}

std::uint64_t JsonObjectReader::unsigned_integer(const std::string& key) {
  const auto& v = required(key);
  // (parsed text holds a non-negative integer as unsigned; a document built in memory may hold it signed)
  if (!v.is_number_integer() || (!v.is_number_unsigned() && v.get<long long>() < 0)) {
    throw InputError(file_, field(key), "a non-negative integer", describe(v));
  }
  return v.get<std::uint64_t>();
}

bool JsonObjectReader::boolean(const std::string& key) {
  const auto& v = required(key);
  if (!v.is_boolean()) throw InputError(file_, field(key), "true or false", describe(v));
  return v.get<bool>();
}

std::string JsonObjectReader::string(const std::string& key) {
  const auto& v = required(key);
  if (!v.is_string()) throw InputError(file_, field(key), "a string", describe(v));
  return v.get<std::string>();
}

Vec2 JsonObjectReader::to_point(const nlohmann::json& value, const std::string& file, const std::string& field) {
  if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number()) {
    throw InputError(file, field, "a point [x, y] of two numbers (metres)", describe(value));
  }
  const Vec2 p{value[0].get<double>(), value[1].get<double>()};
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
    throw InputError(file, field, "finite coordinates", describe(value));
  }
  return p;
}

Vec2 JsonObjectReader::to_position(const nlohmann::json& value, const std::string& file, const std::string& field) {
  const Vec2 p = to_point(value, file, field);
  constexpr double kMax = WorldLimits::kMaxCoordinate_m;
  if (std::fabs(p.x()) > kMax || std::fabs(p.y()) > kMax) {
    throw InputError(file, field, fmt::format("coordinates within ±{} m", kMax), describe(value));
  }
  return p;
}

Vec2 JsonObjectReader::point(const std::string& key) { return to_point(required(key), file_, field(key)); }

Vec2 JsonObjectReader::position(const std::string& key) { return to_position(required(key), file_, field(key)); }

Ring JsonObjectReader::ring(const std::string& key) {
  const auto& v = required(key);
  if (!v.is_array() || v.size() < 3) {
    throw InputError(file_, field(key), "an array of at least 3 points [x, y]", describe(v));
  }
  Ring ring;
  ring.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) ring.push_back(to_position(v[i], file_, element_path(key, i)));
  return ring;
}

Box JsonObjectReader::box(const std::string& key) { return object(key).as_box(); }

Box JsonObjectReader::as_box() {
  const Box b{position("min"), position("max")};
  finish();
  if (!(b.min.x() < b.max.x() && b.min.y() < b.max.y()))
    throw InputError(file_, path_, "min < max in both coordinates");
  return b;
}

JsonObjectReader JsonObjectReader::object(const std::string& key) {
  const auto& v = required(key);
  if (!v.is_object()) throw InputError(file_, field(key), "an object", describe(v));
  return JsonObjectReader(v, file_, field(key));
}

const nlohmann::json& JsonObjectReader::array(const std::string& key) {
  const auto& v = required(key);
  if (!v.is_array()) throw InputError(file_, field(key), "an array", describe(v));
  return v;
}

void JsonObjectReader::finish() const {
  for (const auto& [key, unused] : value_.items()) {
    if (read_.count(key) != 0) continue;
    // (the known keys this object does not hold: a key it holds is no one's misspelling)
    std::vector<std::string> known;
    for (const std::string& name : asked_) {
      if (!value_.contains(name)) known.push_back(name);
    }
    for (const std::string& name : read_) {
      if (!value_.contains(name) && asked_.count(name) == 0) known.push_back(name);
    }
    const std::optional<std::string> near = nearest_name(key, known);
    throw InputError(file_, field(key), "a known field",
                     fmt::format("unknown key \"{}\" ({})", key,
                                 near ? fmt::format("did you mean \"{}\"?", *near) : "misspelt or misplaced?"));
  }
}

}  // namespace certnav
