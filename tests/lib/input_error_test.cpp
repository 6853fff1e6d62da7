// A file that cannot be opened says why (the errno of the failed open), in every reader of a file: JSON
// documents, ROS map YAML and images, gzip and plain text lines, events and the falsify search's runs.
#include "certnav/lib/input_error.hpp"
#include "certnav/analysis/falsify_record.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/lib/gzip_file.hpp"
#include "certnav/lib/json_reader.hpp"
#include "certnav/lib/occupancy_map.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cerrno>
#include <functional>
#include <string>

namespace certnav {
namespace {

// What `read` throws for `path` (fails the test when it throws no InputError).
std::string refusal(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

TEST(InputError, CannotBeOpenedSaysWhy) {
  EXPECT_EQ(cannot_be_opened(ENOENT), "cannot be opened: No such file or directory");
  EXPECT_EQ(cannot_be_opened(EACCES), "cannot be opened: Permission denied");
  EXPECT_EQ(cannot_be_opened(0), "cannot be opened");
}

TEST(InputError, EveryReaderOfAFileSaysWhyItCannotBeOpened) {
  test::TempDir dir;
  const std::string missing = (dir / "missing.json").string();
  // (a path through a regular file: "Not a directory", another reason than a missing file)
  const std::string through_a_file = (dir.write("plain.txt", "x") / "inside.json").string();
  EXPECT_EQ(refusal([&] { (void)parse_json_file(missing); }),
            missing + ": (file): expected a readable JSON file, got it cannot be opened: No such file or directory");
  EXPECT_EQ(refusal([&] { (void)parse_json_file(through_a_file); }),
            through_a_file + ": (file): expected a readable JSON file, got it cannot be opened: Not a directory");
  const std::string ending = "cannot be opened: No such file or directory";
  const auto ends_with_reason = [&](const std::string& what) {
    return what.size() >= ending.size() && what.compare(what.size() - ending.size(), ending.size(), ending) == 0;
  };
  for (const std::function<void()>& read : std::vector<std::function<void()>>{
           [&] { (void)read_ros_map_header(missing); },
           [&] { (void)read_map_image(missing); },
           [&] { LineReader lines(missing); },
           [&] { (void)read_events(missing); },
           [&] { (void)read_falsify_runs(missing); },
       }) {
    const std::string what = refusal(read);
    EXPECT_EQ(what.rfind(missing + ": (file): expected ", 0), 0U) << what;
    EXPECT_TRUE(ends_with_reason(what)) << what;
  }
}

}  // namespace
}  // namespace certnav
