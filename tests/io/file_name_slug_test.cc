#include "lookahead/io/file_name_slug.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "io/test_directory.h"
#include "lookahead/io/atomic_file.h"

namespace lookahead {
namespace {

TEST(FileNameSlugTest, ShortLabelsKeepTheirCharacters) {
  EXPECT_EQ(FileNameSlug("T = 0.15, alpha = 20"), "T0.15_alpha20");
  EXPECT_EQ(FileNameSlug("a (b); c,"), "a_b_c");
  EXPECT_EQ(FileNameSlug("  ,;"), "case");
}

TEST(FileNameSlugTest, LongLabelsAreBoundedAndStayApart) {
  const std::string common(5000, 'x');
  const std::string a = FileNameSlug(common + "a");
  const std::string b = FileNameSlug(common + "b");
  EXPECT_LE(a.size(), kMaxFileNameSlugLength);
  EXPECT_LE(b.size(), kMaxFileNameSlugLength);
  EXPECT_NE(a, b);
  EXPECT_EQ(a.substr(0, 10), common.substr(0, 10));
  // A slug exactly at the bound is kept whole.
  const std::string at_bound(kMaxFileNameSlugLength, 'y');
  EXPECT_EQ(FileNameSlug(at_bound), at_bound);
}

TEST(FileNameSlugTest, TheSlugOfALongLabelIsAFileNameThatCanBeWritten) {
  testing::ScratchDirectory scratch;
  const std::filesystem::path path =
      scratch.path() / (FileNameSlug(std::string(5000, 'L') + ", lookahead rk4") + ".csv");
  WriteFileAtomically(path, "t\n0\n");
  EXPECT_TRUE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace lookahead
