// The sweep checkpoint: rows appended are read back, a partial last line (a kill during a
// write) is dropped and cut off, and a checkpoint of another sweep, or with a row edited or
// corrupted after it was written (its checksum no longer matching), is refused.

#include "lookahead/sweep/sweep_checkpoint.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "io/test_directory.h"

namespace lookahead {
namespace {

SweepRow Row(std::size_t index, double value) { return {index, kSweepOk, {value}, ""}; }

std::string Read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(SweepCheckpointTest, RowsAreReadBackAndAPartialLastLineIsDropped) {
  testing::ScratchDirectory dir;
  const auto path = dir.path() / "sweep.checkpoint";
  {
    SweepCheckpoint checkpoint(path, "grid a=1,2,3", 1, 3);
    EXPECT_TRUE(checkpoint.resumed().empty());
    checkpoint.Append(Row(2, 0.5));
    checkpoint.Append(Row(0, 1.0 / 3.0));
  }
  const std::string complete = Read(path);
  std::ofstream(path, std::ios::app | std::ios::binary) << "1\tok\t0.2";  // killed mid-line
  {
    SweepCheckpoint checkpoint(path, "grid a=1,2,3", 1, 3);
    ASSERT_EQ(checkpoint.resumed().size(), 2u);
    EXPECT_EQ(checkpoint.resumed()[0].index, 2u);
    EXPECT_EQ(checkpoint.resumed()[1].values[0], 1.0 / 3.0);
    EXPECT_EQ(Read(path), complete);  // the partial line is cut off
    checkpoint.Append(Row(1, 7.0));
  }
  SweepCheckpoint checkpoint(path, "grid a=1,2,3", 1, 3);
  EXPECT_EQ(checkpoint.resumed().size(), 3u);
  checkpoint.Remove();
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(SweepCheckpointTest, AnotherSweepsCheckpointIsRefused) {
  testing::ScratchDirectory dir;
  const auto path = dir.path() / "sweep.checkpoint";
  {
    SweepCheckpoint checkpoint(path, "grid a=1,2,3", 1, 3);
    checkpoint.Append(Row(2, 0.5));
  }
  EXPECT_THROW(SweepCheckpoint(path, "grid a=1,2,4", 1, 3), SweepCheckpointMismatch);
  EXPECT_THROW(SweepCheckpoint(path, "grid a=1,2,3", 2, 3), SweepCheckpointMismatch);  // columns
  EXPECT_THROW(SweepCheckpoint(path, "grid a=1,2,3", 1, 2), SweepCheckpointMismatch);  // size
  std::ofstream(dir.path() / "other.txt") << "not a checkpoint\n";
  EXPECT_THROW(SweepCheckpoint(dir.path() / "other.txt", "grid", 1, 3), SweepCheckpointMismatch);
  EXPECT_NE(SweepTextDigest("a"), SweepTextDigest("b"));
  EXPECT_EQ(SweepTextDigest("").size(), 16u);
}

// The text of path with the first occurrence of `from` replaced by `to`.
void ReplaceInFile(const std::filesystem::path& path, const std::string& from,
                   const std::string& to) {
  std::string text = Read(path);
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// The message of the SweepCheckpointMismatch that opening path throws, or "" when none.
std::string MismatchMessage(const std::filesystem::path& path) {
  try {
    SweepCheckpoint checkpoint(path, "grid a=1,2,3", 1, 3);
  } catch (const SweepCheckpointMismatch& error) {
    return error.what();
  }
  return "";
}

TEST(SweepCheckpointTest, ARowEditedToAPlausibleNumberOrCorruptedIsRefusedNamingTheLine) {
  testing::ScratchDirectory dir;
  const auto path = dir.path() / "sweep.checkpoint";
  {
    SweepCheckpoint checkpoint(path, "grid a=1,2,3", 1, 3);
    checkpoint.Append(Row(2, 0.5));
    checkpoint.Append(Row(0, 0.25));
  }
  const std::string written = Read(path);
  ReplaceInFile(path, "\t0.25\t", "\t0.26\t");  // a plausible wrong number on line 4
  const std::string edited = Read(path);
  std::string message = MismatchMessage(path);
  EXPECT_NE(message.find(path.string() + " line 4"), std::string::npos) << message;
  EXPECT_NE(message.find("checksum"), std::string::npos) << message;
  EXPECT_EQ(Read(path), edited);  // the file left alone
  std::ofstream(path, std::ios::binary | std::ios::trunc) << written;
  ReplaceInFile(path, "2\tok", "1\tok");  // the index of line 3 changed
  message = MismatchMessage(path);
  EXPECT_NE(message.find(path.string() + " line 3"), std::string::npos) << message;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << written;
  ReplaceInFile(path, "\t0.25\t\t", "\t0.25\t");  // a byte lost: the checksum field moves
  EXPECT_NE(MismatchMessage(path).find(" line 4"), std::string::npos);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << written;
  EXPECT_EQ(MismatchMessage(path), "");  // the untouched file resumes
}

}  // namespace
}  // namespace lookahead
