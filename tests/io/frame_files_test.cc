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

TEST(FrameFiles, RemovesTheFilesAPredicateAccepts) {
  test::TempDir dir;
  for (const char* name : {"prediction_01.ply", "prediction_02.ply", "notes.ply", "keep.txt"}) {
    test::WriteFile(dir / name, "x");
  }
  fs::create_directories(dir / "prediction_03.ply");  // a folder is never removed
  RemoveFilesIf(dir.path(), [](const fs::path& path) {
    return path.filename().string().rfind("prediction_", 0) == 0;
  });
  std::set<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    left.insert(entry.path().filename().string());
  }
  EXPECT_EQ(left, (std::set<std::string>{"notes.ply", "keep.txt", "prediction_03.ply"}));
  EXPECT_NO_THROW(RemoveFilesIf(dir / "absent", [](const fs::path&) { return true; }));
}

}  // namespace
}  // namespace ncslam::io
