// The one JSON parse point: a key repeated in its object is refused at any depth, named by its path,
// while the same key in different objects is not; world positions are bounded where they are read; and an
// unknown key is named with the known key it most likely stands for.
#include "certnav/lib/json_reader.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/world_limits.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace certnav {
namespace {

// The InputError parse_json_text throws for `text` (fails the test when it parses).
std::string refusal(const std::string& text, const std::string& source = "doc.json") {
  try {
    (void)parse_json_text(text, source);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << text;
  return {};
}

TEST(JsonReader, RefusesAKeyRepeatedAtTheTop) {
  const std::string what = refusal(R"({"name": "b", "name": "c"})");
  EXPECT_NE(what.find("doc.json: name: expected each key once in its object"), std::string::npos) << what;
  EXPECT_NE(what.find("\"name\" a second time"), std::string::npos) << what;
}

TEST(JsonReader, NamesARepeatedKeyByItsPath) {
  EXPECT_NE(refusal(R"({"robots": [{"label": "a"}, {"label": "b"}, {"label": "c", "label": "d"}]})")
                .find(": robots[2].label: "),
            std::string::npos);
  EXPECT_NE(refusal(R"({"parameters": {"field": {"k_goal": 1, "k_goal": 2}}})").find(": parameters.field.k_goal: "),
            std::string::npos);
  // Arrays within arrays, values and objects mixed, and a document that is an array.
  EXPECT_NE(refusal(R"({"a": [1, [2, {"x": 1}], [3, [4, {"y": 1, "y": 2}]]]})").find(": a[2][1][1].y: "),
            std::string::npos);
  EXPECT_NE(refusal(R"([{"k": 1}, {"k": 1, "k": 1}])").find(": [1].k: "), std::string::npos);
  // The key after a nested object that holds the same key is still the outer object's second.
  EXPECT_NE(refusal(R"({"s": {"s": 1}, "t": 2, "s": 3})").find(": s: "), std::string::npos);
}

TEST(JsonReader, NamesTheLineOfAJsonLinesDocument) {
  EXPECT_NE(refusal(R"({"status": "success", "status": "timeout"})", "runs.jsonl:7").find("runs.jsonl:7: status: "),
            std::string::npos);
}

TEST(JsonReader, KeepsTheSameKeyInDifferentObjects) {
  const std::string text = R"({"robots": [{"radius_m": 0.2, "start": [0, 0]}, {"radius_m": 0.3, "start": [1, 1]}],)"
                           R"( "a": {"radius_m": {"radius_m": 1}}, "b": [[{"k": 1}], [{"k": 2}]]})";
  const nlohmann::json parsed = parse_json_text(text, "doc.json");
  EXPECT_EQ(parsed, nlohmann::json::parse(text));  // the document is unchanged by the check
  EXPECT_EQ(parsed["robots"][1]["radius_m"], 0.3);
}

TEST(JsonReader, RefusesPositionsBeyondTheWorldsRange) {
  const double max = WorldLimits::kMaxCoordinate_m;
  const nlohmann::json doc = {{"edge", {-max, max}}, {"far", {1e308, 0.0}}, {"near_far", {0.0, -max * 1.0000001}}};
  JsonObjectReader reader(doc, "doc.json", "");
  EXPECT_EQ(reader.position("edge"), Vec2(-max, max));
  EXPECT_EQ(reader.point("far"), Vec2(1e308, 0.0));  // a point that is no position (a coefficient) is not bounded
  for (const char* key : {"far", "near_far"}) {
    try {
      (void)reader.position(key);
      ADD_FAILURE() << key << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(
          std::string(e.what()).find(std::string("doc.json: ") + key + ": expected coordinates within ±1000000 m"),
          std::string::npos)
          << e.what();
    }
  }
}

// The InputError `read` throws on a reader of `document` (fails the test when it throws none).
template <class Read>
std::string reader_refusal(const nlohmann::json& document, Read read) {
  try {
    JsonObjectReader reader(document, "doc.json", "robots[0]");
    read(reader);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << document.dump();
  return {};
}

TEST(JsonReader, NamesAMisspeltRequiredKeyAsTheKeyItStandsFor) {
  const nlohmann::json robot = {{"raduis_m", 0.3}, {"start", {0, 0}}};
  const std::string what = reader_refusal(robot, [](JsonObjectReader& r) { (void)r.positive("radius_m"); });
  EXPECT_EQ(what,
            "doc.json: robots[0].raduis_m: expected a known field, got unknown key \"raduis_m\" (did you mean "
            "\"radius_m\"? it is required and missing)");
  // A key already known (asked for, read) is never taken for a misspelling, nor a key far from it.
  EXPECT_EQ(reader_refusal({{"radius", 0.3}},
                           [](JsonObjectReader& r) {
                             (void)r.has("radius");
                             (void)r.positive("radius_m");
                           }),
            "doc.json: robots[0].radius_m: expected a value (the field is missing)");
  EXPECT_EQ(reader_refusal({{"colour", "red"}}, [](JsonObjectReader& r) { (void)r.positive("radius_m"); }),
            "doc.json: robots[0].radius_m: expected a value (the field is missing)");
}

TEST(JsonReader, NamesAnUnknownKeyWithTheNearestKeyTheObjectMayHold) {
  const auto finish_after = [](std::vector<std::string> asked) {
    return [asked](JsonObjectReader& r) {
      for (const std::string& key : asked) (void)r.has(key);
      r.finish();
    };
  };
  EXPECT_EQ(reader_refusal({{"timeout_sec", 5}}, finish_after({"timeout_s", "planning_budget_s"})),
            "doc.json: robots[0].timeout_sec: expected a known field, got unknown key \"timeout_sec\" (did you mean "
            "\"timeout_s\"?)");
  // Nothing near, or the near key present beside it: only unknown.
  EXPECT_EQ(reader_refusal({{"colour", "red"}}, finish_after({"label"})),
            "doc.json: robots[0].colour: expected a known field, got unknown key \"colour\" (misspelt or misplaced?)");
  EXPECT_EQ(reader_refusal({{"labl", "a"}, {"label", "a"}},
                           [](JsonObjectReader& r) {
                             (void)r.string("label");
                             r.finish();
                           }),
            "doc.json: robots[0].labl: expected a known field, got unknown key \"labl\" (misspelt or misplaced?)");
  // A key read is known too.
  EXPECT_EQ(reader_refusal({{"start", {0, 0}}, {"goall", {1, 1}}},
                           [](JsonObjectReader& r) {
                             (void)r.point("start");
                             (void)r.null("goal");
                             r.finish();
                           }),
            "doc.json: robots[0].goall: expected a known field, got unknown key \"goall\" (did you mean \"goal\"?)");
}

}  // namespace
}  // namespace certnav
