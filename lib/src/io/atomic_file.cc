#include "lookahead/io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

std::atomic<unsigned long long> temporary_counter{0};

// The system's text for the current errno, or `fallback` when errno says nothing.
std::string ErrnoText(int error_number, const char* fallback) {
  return error_number != 0 ? std::string(std::strerror(error_number)) : std::string(fallback);
}

[[noreturn]] void ThrowWriteError(const std::filesystem::path& path, std::string_view what,
                                  const std::string& reason) {
  std::string message = "Cannot write ";
  message.append(path.string()).append(": ").append(what).append(": ").append(reason);
  throw std::runtime_error(message);
}

[[noreturn]] void ThrowInvalidDirectory(const std::filesystem::path& dir,
                                        const std::string& reason) {
  ThrowInvalidArgument("output directory", "out", dir.string(),
                       "a writable directory (" + reason + ")");
}

}  // namespace

std::filesystem::path MakeTemporaryPath(const std::filesystem::path& target) {
  const unsigned long long counter = temporary_counter.fetch_add(1);
  std::string name = ".";
  name.append(target.filename().string())
      .append(".tmp.")
      .append(std::to_string(static_cast<long long>(::getpid())))
      .append(".")
      .append(std::to_string(counter));
  return target.parent_path() / name;
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view content) {
  AtomicFileWriter writer(path);
  writer.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  writer.Commit();
}

void EnsureWritableDirectory(const std::filesystem::path& dir) {
  if (dir.empty()) ThrowInvalidDirectory(dir, "empty path");
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) ThrowInvalidDirectory(dir, error.message());
  if (!std::filesystem::is_directory(dir, error)) {
    ThrowInvalidDirectory(dir, error ? error.message() : std::string("not a directory"));
  }
  // access(W_OK) is not enough (root passes it everywhere, ACLs and read-only mounts differ):
  // actually create and remove a probe file.
  const std::filesystem::path probe = MakeTemporaryPath(dir / "write_probe");
  errno = 0;
  std::ofstream probe_stream(probe, std::ios::binary | std::ios::trunc);
  if (!probe_stream) {
    ThrowInvalidDirectory(dir, ErrnoText(errno, "cannot create a file in it"));
  }
  probe_stream.close();
  std::filesystem::remove(probe, error);
  if (error) ThrowInvalidDirectory(dir, "cannot remove a file in it: " + error.message());
}

AtomicFileWriter::AtomicFileWriter(std::filesystem::path path)
    : path_(std::move(path)), temporary_path_(MakeTemporaryPath(path_)) {
  if (path_.filename().empty()) {
    throw std::runtime_error("Cannot write " + path_.string() + ": not a file name");
  }
  errno = 0;
  stream_.open(temporary_path_, std::ios::binary | std::ios::trunc);
  if (!stream_) {
    const int error_number = errno;
    Discard();
    ThrowWriteError(path_, "cannot create temporary " + temporary_path_.filename().string(),
                    ErrnoText(error_number, "open failed"));
  }
}

AtomicFileWriter::~AtomicFileWriter() {
  if (!finished_) Discard();
}

std::ostream& AtomicFileWriter::stream() {
  if (finished_) throw std::logic_error("AtomicFileWriter::stream() after Commit()");
  return stream_;
}

void AtomicFileWriter::Commit() {
  if (finished_) throw std::logic_error("AtomicFileWriter::Commit() called twice");
  finished_ = true;
  errno = 0;
  stream_.flush();
  const bool flushed = static_cast<bool>(stream_);
  int error_number = errno;
  stream_.close();
  if (!flushed || stream_.fail()) {
    if (error_number == 0) error_number = errno;
    Discard();
    ThrowWriteError(path_, "writing temporary " + temporary_path_.filename().string() + " failed",
                    ErrnoText(error_number, "stream error"));
  }
  std::error_code error;
  std::filesystem::rename(temporary_path_, path_, error);
  if (error) {
    Discard();
    ThrowWriteError(path_, "rename from temporary failed", error.message());
  }
  committed_ = true;
}

void AtomicFileWriter::Discard() noexcept {
  if (stream_.is_open()) stream_.close();
  std::error_code ignored;
  std::filesystem::remove(temporary_path_, ignored);
}

}  // namespace lookahead
