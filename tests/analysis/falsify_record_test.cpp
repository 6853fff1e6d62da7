// certnav falsify's records: what the command line writes reads back the same, and a falsify.json whose
// verdict, runs or worst run disagree with the rest is refused, naming the field.
#include "certnav/analysis/falsify_record.hpp"
#include "certnav/lib/input_error.hpp"

#include <gtest/gtest.h>

#include <functional>

namespace certnav {
namespace {

FalsifyRecord a_search() {
  FalsifyRecord f;
  f.scene = "/scenes/scene1.json";
  f.method = Method::kField;
  f.robots = 2;
  f.seed = 7;
  f.objective = "clearance";
  f.search = "falsify";
  f.budget_runs = 10;
  f.runs = 4;
  f.space = {1, 1.0, 0.5, 0.5, 12, 0.0, 0.1};
  f.timeout_s = 60.0;
  f.first_violation_run = 3;
  f.worst = {3, -0.01, kNoMargin, "unsafe", 1};
  f.wall_time_s = 12.5;
  return f;
}

TEST(FalsifyRecord, WhatIsWrittenReadsBackTheSame) {
  const nlohmann::json written = to_json(a_search());
  EXPECT_EQ(to_json(falsify_record_from_json(written, "falsify.json")), written);
  EXPECT_EQ(written["verdict"], "violation found");
  EXPECT_TRUE(written["worst"]["between_steps_bound"].is_null());  // (nothing monitored: null, read as none)
  FalsifyRunRecord run{2, "refine", {0.1, -0.2}, 0.25, kNoMargin, false, true, "success", 0, "scenes/run-0002.json"};
  const nlohmann::json line = to_json(run);
  EXPECT_EQ(to_json(falsify_run_from_json(line, "runs.jsonl:3")), line);
}

TEST(FalsifyRecord, AVerdictOrRunThatDisagreesWithTheRestIsRefused) {
  const auto refused = [](const std::function<void(nlohmann::json&)>& edit, const std::string& field) {
    nlohmann::json j = to_json(a_search());
    edit(j);
    try {
      (void)falsify_record_from_json(j, "falsify.json");
    } catch (const InputError& e) {
      return std::string(e.what()).find(field) != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(refused([](nlohmann::json& j) { j["verdict"] = "no violation"; }, "verdict"));
  EXPECT_TRUE(refused([](nlohmann::json& j) { j["violation"] = false; }, "violation"));
  EXPECT_TRUE(refused([](nlohmann::json& j) { j["worst"]["run"] = 9; }, "worst.run"));
  EXPECT_TRUE(refused([](nlohmann::json& j) { j["first_violation_run"] = 4; }, "first_violation_run"));
  EXPECT_TRUE(refused([](nlohmann::json& j) { j["law"] = "sloppy"; }, "law"));
  EXPECT_TRUE(refused([](nlohmann::json& j) { j["space"]["gain"] = 1; }, "space.gain"));
  EXPECT_FALSE(refused([](nlohmann::json&) {}, ""));
}

}  // namespace
}  // namespace certnav
