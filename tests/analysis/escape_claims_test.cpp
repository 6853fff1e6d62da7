// The escapes room of `certnav check` (analysis/src/escape_claims.hpp), in-process on a genuine hybrid
// run of Scene 1 with the paper's EST (seed 1 has escapes): every certificate is re-verified and tied to
// the trace row of its planner call, and every run of escape rows becomes an escape with the motion of
// its certificate. A sound certificate of another seed's run, a planner call at a time that is no row of
// the trace, and a deleted certificate each fail with the verdict that names them (a certificate the
// summary still lists but the directory lacks is an InputError naming the file: `certnav check` exits 2).
#include "escape_claims.hpp"

#include "certnav/analysis/run_record.hpp"
#include "certnav/certificates/tube_certificate.hpp"
#include "certnav/lib/input_error.hpp"
#include "test_utilities/genuine_runs.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

// (The fixture is named after the room; the room's result type certnav::EscapeClaims is always named in full.)
namespace {

using namespace certnav;  // NOLINT(google-build-using-namespace)
namespace fs = std::filesystem;
using test::fails;
using test::verdict_of;
using test::verdicts_text;

class EscapeClaims : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<test::TempDir>();
    for (const auto& [seed, name] : {std::pair<std::uint64_t, const char*>{1, "run"}, {2, "other"}}) {
      test::make_run(*dir_ / name, Method::kHybrid, PlannerChoice::kEst, seed);
    }
    files_ = std::make_unique<test::RunFiles>(test::read_run_files(run_dir()));
  }
  static void TearDownTestSuite() {
    files_.reset();
    dir_.reset();
  }

  static fs::path run_dir() { return *dir_ / "run"; }
  static fs::path other_dir() { return *dir_ / "other"; }
  static const test::RunFiles& run() { return *files_; }
  // The room on the run's own files read from `dir` (a damaged copy), with the summary given.
  static certnav::EscapeClaims escapes_of(const fs::path& dir, const RunSummary& summary) {
    return check_escapes(dir, summary, run().prepared, run().funnel, run().trace, run().events);
  }

  static std::unique_ptr<test::TempDir> dir_;
  static std::unique_ptr<test::RunFiles> files_;
};
std::unique_ptr<test::TempDir> EscapeClaims::dir_;
std::unique_ptr<test::RunFiles> EscapeClaims::files_;

TEST_F(EscapeClaims, EveryCertificateOfAGenuineRunIsTiedAndEveryEscapeReconstructed) {
  const RunSummary& summary = run().summary;
  ASSERT_GT(summary.escapes, 0) << "Scene 1's four robots with EST, seed 1, are expected to need escapes";
  const certnav::EscapeClaims claims = escapes_of(run_dir(), summary);
  for (const ClaimVerdict& v : claims.verdicts) EXPECT_TRUE(v.holds && v.checked) << verdicts_text(claims.verdicts);
  EXPECT_TRUE(verdict_of(claims.verdicts, "certificates.rechecked").holds);
  EXPECT_TRUE(verdict_of(claims.verdicts, "certificates.tied").holds);
  EXPECT_TRUE(verdict_of(claims.verdicts, "escapes.executed").holds);

  // Each escape: the rows of one run of escape rows, its call the last field row before them, its motion
  // from the certificate of the executed call, timed from that row to where the rows end.
  const std::vector<const PlannerCallRecord*> calls = summary.executed_calls();
  const std::vector<EscapeRows> segments = escape_rows(run().trace);
  ASSERT_EQ(claims.escapes.size(), static_cast<std::size_t>(summary.escapes));
  ASSERT_EQ(segments.size(), claims.escapes.size());
  const RunTrace& trace = run().trace;
  for (std::size_t j = 0; j < claims.escapes.size(); ++j) {
    const ReplayEscape& e = claims.escapes[j];
    EXPECT_TRUE(verdict_of(claims.verdicts, "escape " + std::to_string(j)).holds);
    EXPECT_EQ(e.call_row + 1, segments[j].first);
    EXPECT_EQ(e.last_row, segments[j].last);
    EXPECT_EQ(trace.phase[e.call_row], trace_columns::kField);
    EXPECT_EQ(trace.t[e.call_row], calls[j]->t);
    EXPECT_EQ(e.motion.start_s, calls[j]->t);
    const TubeCertificate certificate =
        certificate_from_json(test::read_json(run_dir() / *calls[j]->certificate), "certificate");
    EXPECT_EQ(e.motion.moving, certificate.request.moving);
    EXPECT_EQ(e.motion.hold, trace.x[e.call_row]);
    EXPECT_NEAR(e.motion.end_s, trace.t[e.last_row], 1e-9 * (1.0 + e.motion.end_s)) << "escape " << j;
  }
}

TEST_F(EscapeClaims, ASoundCertificateOfAnotherSeedsRunIsNotTiedToThisTrace) {
  // An executed escape of this run and a certificate of seed 2's run that moves the same robots (so that
  // what catches it is where the robots are, not which robots move).
  const std::vector<const PlannerCallRecord*> calls = run().summary.executed_calls();
  const RunSummary other = read_run_summary(other_dir());
  std::size_t escape = calls.size();
  std::string file, foreign;
  for (std::size_t j = 0; j < calls.size() && escape == calls.size(); ++j) {
    for (const std::string& f : other.certificates) {
      const TubeCertificate c = certificate_from_json(test::read_json(other_dir() / f), f);
      if (c.certified && c.request.moving == calls[j]->robots) {
        escape = j;
        file = *calls[j]->certificate;
        foreign = f;
        break;
      }
    }
  }
  ASSERT_LT(escape, calls.size()) << "no certificate of seed 2 moves the robots of one of seed 1's escapes";
  test::TempDir scratch;
  const fs::path copy = test::copy_run(run_dir(), scratch / "run");
  fs::copy_file(other_dir() / foreign, copy / file, fs::copy_options::overwrite_existing);

  const certnav::EscapeClaims claims = escapes_of(copy, run().summary);
  // A certificate of a real run is sound on the same scene: only its tie to this trace catches it.
  EXPECT_TRUE(verdict_of(claims.verdicts, "certificates.rechecked").holds) << verdicts_text(claims.verdicts);
  EXPECT_TRUE(fails(claims.verdicts, "certificates.tied")) << verdicts_text(claims.verdicts);
  const ClaimVerdict tie = verdict_of(claims.verdicts, "certificate " + file);
  EXPECT_FALSE(tie.holds);
  EXPECT_NE(tie.detail.find("does not start where the trace has it"), std::string::npos) << tie.detail;
  EXPECT_TRUE(fails(claims.verdicts, "escape " + std::to_string(escape))) << verdicts_text(claims.verdicts);
  EXPECT_EQ(claims.escapes.size() + 1, calls.size());  // (not replayed)
}

TEST_F(EscapeClaims, APlannerCallAtATimeThatIsNoTraceRowFails) {
  RunSummary summary = run().summary;
  PlannerCallRecord& call = *std::find_if(summary.planner_calls->begin(), summary.planner_calls->end(),
                                          [](const PlannerCallRecord& c) { return c.executed && c.certificate; });
  call.t = std::nextafter(call.t, std::numeric_limits<double>::infinity());  // one ulp later: between two rows
  const certnav::EscapeClaims claims = escapes_of(run_dir(), summary);
  EXPECT_TRUE(fails(claims.verdicts, "certificates.tied")) << verdicts_text(claims.verdicts);
  const ClaimVerdict tie = verdict_of(claims.verdicts, "certificate " + *call.certificate);
  EXPECT_FALSE(tie.holds);
  EXPECT_NE(tie.detail.find("is no row of the trace"), std::string::npos) << tie.detail;
  const ClaimVerdict escape = verdict_of(claims.verdicts, "escape 0");
  EXPECT_FALSE(escape.holds);
  EXPECT_NE(escape.detail.find("is not the row before its escape rows"), std::string::npos) << escape.detail;
  EXPECT_TRUE(verdict_of(claims.verdicts, "certificates.rechecked").holds);  // (the file itself is sound)
}

TEST_F(EscapeClaims, ACertificateTheSummaryListsButTheDirectoryLacksIsAnInputErrorNamingIt) {
  const std::string file = run().summary.certificates.back();
  test::TempDir scratch;
  const fs::path copy = test::copy_run(run_dir(), scratch / "run");
  fs::remove(copy / file);
  try {
    (void)escapes_of(copy, run().summary);
    ADD_FAILURE() << "a missing certificate was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

TEST_F(EscapeClaims, ACertificateDeletedAndDroppedFromTheSummaryFailsTheTieOfItsPlannerCall) {
  RunSummary summary = run().summary;
  const std::vector<const PlannerCallRecord*> calls = summary.executed_calls();
  const std::size_t last = calls.size() - 1;
  const std::string file = *calls[last]->certificate;
  test::TempDir scratch;
  const fs::path copy = test::copy_run(run_dir(), scratch / "run");
  fs::remove(copy / file);
  summary.certificates.erase(std::find(summary.certificates.begin(), summary.certificates.end(), file));

  const certnav::EscapeClaims claims = escapes_of(copy, summary);
  // One certification event more than certificate files; the planner call names a file that is not the
  // summary's and cannot be read; its escape has no certificate.
  EXPECT_TRUE(fails(claims.verdicts, "certificates.rechecked")) << verdicts_text(claims.verdicts);
  EXPECT_TRUE(fails(claims.verdicts, "certificates.tied")) << verdicts_text(claims.verdicts);
  EXPECT_TRUE(fails(claims.verdicts, "certificate " + file)) << verdicts_text(claims.verdicts);
  EXPECT_TRUE(fails(claims.verdicts, "escape " + std::to_string(last))) << verdicts_text(claims.verdicts);
  EXPECT_EQ(claims.escapes.size(), last);
}

}  // namespace
