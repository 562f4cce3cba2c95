#include "ncslam/io/frame_files.h"

#include <gtest/gtest.h>

#include <set>

#include "tests/file_test_util.h"

namespace ncslam::io {
namespace {

namespace fs = std::filesystem;

TEST(FrameFiles, RemovesOnlyFilesNamedByFrameIndex) {
  test::TempDir dir;
  for (const char* name : {"000000.png", "12.txt", "000003.png", "notes.txt", "left.png",
                           "000004.PNG", ".000005.partial-7.txt"}) {
    test::WriteFile(dir / name, "x");
  }
  fs::create_directories(dir / "000006.png");  // a folder, not a frame file
  RemoveFrameFiles(dir.path());
  std::set<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    left.insert(entry.path().filename().string());
  }
  EXPECT_EQ(left, (std::set<std::string>{"notes.txt", "left.png", "000004.PNG",
                                         ".000005.partial-7.txt", "000006.png"}));
  EXPECT_NO_THROW(RemoveFrameFiles(dir / "absent"));
}

}  // namespace
}  // namespace ncslam::io
