// The run directory's schema: every name round-trips, and a reader refuses what is not in it.
#include "certnav/analysis/run_record.hpp"
#include "certnav/lib/input_error.hpp"

#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace certnav {
namespace {

TEST(RunRecord, EveryNameRoundTrips) {
  for (RunStatus s : {RunStatus::kSuccess, RunStatus::kDeadlock, RunStatus::kTimeout, RunStatus::kUnsafe,
                      RunStatus::kIntegratorFailure}) {
    EXPECT_EQ(run_status_from_string(to_string(s)), s);
  }
  for (Method m : {Method::kField, Method::kHybrid, Method::kCentralized})
    EXPECT_EQ(method_from_string(to_string(m)), m);
  for (int k = 0; k <= static_cast<int>(EventType::kLeftWorkspace); ++k) {  // (the last of the enumeration)
    const auto type = static_cast<EventType>(k);
    EXPECT_NE(to_string(type), "?");
    EXPECT_EQ(event_type_from_string(to_string(type)), type);
  }
  for (PlannerChoice p : {PlannerChoice::kPortfolio, PlannerChoice::kEst, PlannerChoice::kRrtConnect}) {
    EXPECT_NE(to_string(p), "?");
    EXPECT_EQ(planner_choice_from_string(to_string(p)), p);
  }
  for (ControlLaw law : {ControlLaw::kCorrected, ControlLaw::kPrinted})
    EXPECT_EQ(control_law_from_string(to_string(law)), law);
  EXPECT_EQ(alternatives_in(planner_choice_names()), "portfolio, est or rrt-connect");
  EXPECT_FALSE(planner_choice_from_string("EST"));
  EXPECT_FALSE(run_status_from_string("banana"));
  EXPECT_EQ(to_string(RunStatus::kIntegratorFailure), "integrator_failure");
  EXPECT_EQ(run_files::certificate(7), "certificates/escape-007.json");
  EXPECT_EQ(trace_columns::header(2), "t,phase,x0,y0,vx0,vy0,x1,y1,vx1,vy1");
  EXPECT_TRUE(is_safety_event(EventType::kMarginZero));
  EXPECT_FALSE(is_safety_event(EventType::kArrival));
}

// The invocation's planner: recorded where its method's record must say it, none meaning the paper's EST
// (the manifests written before the hybrid had a choice), none at all for the field.
TEST(RunRecord, TheInvocationsPlannerReadsBackAndNoneMeansEst) {
  EXPECT_EQ(default_planner(Method::kHybrid), PlannerChoice::kPortfolio);
  EXPECT_EQ(default_planner(Method::kCentralized), PlannerChoice::kEst);
  EXPECT_FALSE(default_planner(Method::kField));
  RunManifest m;
  m.certnav_version = "x";
  m.invocation.method = Method::kHybrid;
  m.invocation.law = ControlLaw::kPrinted;
  EXPECT_EQ(m.invocation.planner_that_ran(), PlannerChoice::kEst);
  RunManifest back = manifest_from_json(manifest_to_json(m), "manifest.json");
  EXPECT_FALSE(back.invocation.planner);
  EXPECT_EQ(back.invocation.law, ControlLaw::kPrinted);
  m.invocation.planner = PlannerChoice::kRrtConnect;
  back = manifest_from_json(manifest_to_json(m), "manifest.json");
  EXPECT_EQ(back.invocation.planner_that_ran(), PlannerChoice::kRrtConnect);
  m.invocation.method = Method::kField;
  EXPECT_FALSE(m.invocation.planner_that_ran());
  nlohmann::json bad = manifest_to_json(m);
  bad["invocation"]["planner"] = "dijkstra";
  try {
    (void)manifest_from_json(bad, "manifest.json");
    ADD_FAILURE() << "an unknown planner was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("invocation.planner"), std::string::npos) << e.what();
  }
}

TEST(RunRecord, EventsRoundTripAndAnUnknownTypeIsRefused) {
  test::TempDir dir;
  const MonitorEvent e{1.5, EventType::kEscapeCertified, {0, 3}, 0.02, "3 waypoints"};
  {
    std::ofstream out(dir.path() / "events.jsonl");
    out << event_to_json(e).dump() << "\n";
  }
  const std::vector<MonitorEvent> read = read_events(dir.path() / "events.jsonl");
  ASSERT_EQ(read.size(), 1U);
  EXPECT_EQ(read[0].type, e.type);
  EXPECT_EQ(read[0].robots, e.robots);
  EXPECT_EQ(read[0].t, e.t);
  EXPECT_EQ(read[0].detail, e.detail);
  {
    std::ofstream out(dir.path() / "events.jsonl", std::ios::app);
    out << R"({"t":2,"type":"banana","robots":[],"size":0,"detail":""})"
        << "\n";
  }
  try {
    (void)read_events(dir.path() / "events.jsonl");
    FAIL() << "an unknown event type was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("line 2"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace certnav
