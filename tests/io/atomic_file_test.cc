#include "lookahead/io/atomic_file.h"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "io/test_directory.h"
#include "test_utilities/file_contents.h"

namespace lookahead {
namespace {

using ::lookahead::testing::ScratchDirectory;
using test::ReadFile;

void WriteRegularFile(const std::filesystem::path& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  out << content;
}

TEST(AtomicFileTest, WritesNewFileAndLeavesNoTemporary) {
  ScratchDirectory dir;
  const auto path = dir.path() / "a.txt";
  WriteFileAtomically(path, "hello\nworld\n");
  EXPECT_EQ(ReadFile(path), "hello\nworld\n");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"a.txt"});
}

TEST(AtomicFileTest, ReplacesExistingContentCompletely) {
  ScratchDirectory dir;
  const auto path = dir.path() / "a.txt";
  WriteRegularFile(path, std::string(1000, 'x'));
  WriteFileAtomically(path, "short");
  EXPECT_EQ(ReadFile(path), "short");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"a.txt"});
}

TEST(AtomicFileTest, KeepsBinaryContentAndEmbeddedZeros) {
  ScratchDirectory dir;
  const auto path = dir.path() / "b.bin";
  const std::string content("a\0b\r\nc", 6);
  WriteFileAtomically(path, content);
  EXPECT_EQ(ReadFile(path), content);
}

TEST(AtomicFileTest, TemporaryNamesAreHiddenInSameDirectoryAndUnique) {
  const std::filesystem::path target = "/some/dir/summary.json";
  const auto first = MakeTemporaryPath(target);
  const auto second = MakeTemporaryPath(target);
  EXPECT_EQ(first.parent_path(), target.parent_path());
  EXPECT_EQ(first.filename().string().rfind(".summary.json.tmp.", 0), 0u) << first;
  EXPECT_NE(first, second);
}

TEST(AtomicFileTest, FailureWhenParentIsARegularFileThrowsNamingPathAndLeavesNothing) {
  ScratchDirectory dir;
  WriteRegularFile(dir.path() / "file", "content");
  const auto path = dir.path() / "file" / "out.txt";
  try {
    WriteFileAtomically(path, "data");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find("Not a directory"), std::string::npos) << message;  // ENOTDIR text
  }
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"file"});
  EXPECT_EQ(ReadFile(dir.path() / "file"), "content");
}

TEST(AtomicFileTest, FailureWhenDirectoryIsMissingThrows) {
  ScratchDirectory dir;
  const auto path = dir.path() / "missing" / "out.txt";
  EXPECT_THROW(WriteFileAtomically(path, "data"), std::runtime_error);
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(AtomicFileTest, FailedRenameOntoDirectoryRemovesTemporaryAndKeepsTarget) {
  ScratchDirectory dir;
  // The target is a non-empty directory: opening the temporary works, the rename fails.
  const auto target = dir.path() / "target";
  std::filesystem::create_directory(target);
  WriteRegularFile(target / "inside", "x");
  try {
    WriteFileAtomically(target, "data");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("rename"), std::string::npos) << error.what();
  }
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"target"});
  EXPECT_TRUE(std::filesystem::is_directory(target));
}

TEST(AtomicFileWriterTest, CommitWritesStreamedContent) {
  ScratchDirectory dir;
  const auto path = dir.path() / "big.csv";
  {
    AtomicFileWriter writer(path);
    for (int i = 0; i < 10000; ++i) writer.stream() << i << '\n';
    EXPECT_FALSE(std::filesystem::exists(path)) << "target must not appear before Commit()";
    EXPECT_TRUE(std::filesystem::exists(writer.temporary_path()));
    writer.Commit();
    EXPECT_TRUE(writer.committed());
    EXPECT_THROW(writer.Commit(), std::logic_error);
    EXPECT_THROW(writer.stream(), std::logic_error);
  }
  const std::string content = ReadFile(path);
  EXPECT_EQ(content.substr(0, 4), "0\n1\n");
  EXPECT_EQ(content.substr(content.size() - 5), "9999\n");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"big.csv"});
}

TEST(AtomicFileWriterTest, DestructionWithoutCommitRemovesTemporaryAndKeepsOldTarget) {
  ScratchDirectory dir;
  const auto path = dir.path() / "result.csv";
  WriteRegularFile(path, "old");
  try {
    AtomicFileWriter writer(path);
    writer.stream() << "partial";
    throw std::runtime_error("study failed half way");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(ReadFile(path), "old");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"result.csv"});
}

TEST(EnsureWritableDirectoryTest, CreatesMissingNestedDirectories) {
  ScratchDirectory dir;
  const auto nested = dir.path() / "results" / "figure2";
  EnsureWritableDirectory(nested);
  EXPECT_TRUE(std::filesystem::is_directory(nested));
  EXPECT_TRUE(std::filesystem::is_empty(nested)) << "the probe file must be removed";
  EnsureWritableDirectory(nested);  // existing directory: fine
}

TEST(EnsureWritableDirectoryTest, RegularFileInTheWayIsInvalidArgument) {
  ScratchDirectory dir;
  WriteRegularFile(dir.path() / "file", "x");
  for (const auto& bad : {dir.path() / "file", dir.path() / "file" / "sub"}) {
    try {
      EnsureWritableDirectory(bad);
      FAIL() << "expected std::invalid_argument for " << bad;
    } catch (const std::invalid_argument& error) {
      const std::string message = error.what();
      EXPECT_EQ(message.rfind("Invalid output directory: out = " + bad.string() +
                                  "; must be a writable directory (",
                              0),
                0u)
          << message;
    }
  }
}

TEST(EnsureWritableDirectoryTest, EmptyPathIsInvalidArgument) {
  EXPECT_THROW(EnsureWritableDirectory(""), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
