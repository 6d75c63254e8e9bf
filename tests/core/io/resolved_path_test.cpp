#include "blendmetric/io/resolved_path.h"

#include <gtest/gtest.h>

#include "support/cli_runner.h"

namespace blendmetric {
namespace {

namespace fs = std::filesystem;

// One folder, four spellings: relative, with a trailing slash, through "..", through a
// symlink. The answer is the folder's absolute path, built here by hand.
TEST(ResolvedPath, EverySpellingOfOneFolderGivesItsAbsolutePath) {
  testing::TempDir dir;
  fs::create_directories(dir / "a" / "face");
  fs::create_directory_symlink(dir / "a", dir / "link");
  const fs::path expected = fs::canonical(dir.path()) / "a" / "face";
  const fs::path cwd = fs::current_path();
  fs::current_path(dir.path());
  EXPECT_EQ(resolved_path("a/face"), expected);
  EXPECT_EQ(resolved_path("./a/face/"), expected);
  EXPECT_EQ(resolved_path("a/face/../face"), expected);
  EXPECT_EQ(resolved_path("link/face"), expected);
  // A file that does not exist yet keeps its name under the resolved folder.
  EXPECT_EQ(resolved_path("link/new.csv"), fs::canonical(dir.path()) / "a" / "new.csv");
  fs::current_path(cwd);
}

}  // namespace
}  // namespace blendmetric
