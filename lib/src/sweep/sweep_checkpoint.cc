#include "lookahead/sweep/sweep_checkpoint.h"

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <utility>

namespace lookahead {
namespace {

std::string OneLine(std::string text) {
  for (char& ch : text) {
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  return text;
}

std::runtime_error CheckpointIoError(const std::filesystem::path& path, const char* what) {
  return std::runtime_error("sweep checkpoint " + path.string() + ": cannot " + what + " (" +
                            std::strerror(errno) + ")");
}

// A checkpoint line: the row's text, a tab and SweepTextDigest of that text.
std::string ChecksummedLine(const std::string& row_text) {
  return row_text + "\t" + SweepTextDigest(row_text) + "\n";
}

// The row text of a checkpoint line whose checksum matches it.
// @throws std::invalid_argument when the checksum is missing or does not match (the row was
//   edited or corrupted after it was written).
std::string CheckedRowText(const std::string& line) {
  const std::size_t tab = line.rfind('\t');
  if (tab == std::string::npos) throw std::invalid_argument("no row checksum");
  const std::string text = line.substr(0, tab);
  const std::string stored = line.substr(tab + 1);
  const std::string computed = SweepTextDigest(text);
  if (stored != computed) {
    throw std::invalid_argument("the row's checksum " + stored.substr(0, 32) +
                                " does not match its text (checksum " + computed +
                                "): the row was edited or corrupted after it was written");
  }
  return text;
}

// Reads the rows of an existing checkpoint; returns the length of its good part in bytes.
std::size_t ReadCheckpoint(const std::filesystem::path& path, const std::string& header,
                           std::size_t value_count, std::size_t point_count,
                           std::vector<SweepRow>& rows) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointIoError(path, "read");
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (content.compare(0, header.size(), header) != 0) {
    throw SweepCheckpointMismatch(
        "the checkpoint " + path.string() +
        " belongs to another sweep (other case, grid or --what); delete it to start afresh, or "
        "use another --out");
  }
  std::set<std::size_t> seen;
  std::size_t good = header.size();
  std::size_t line_number = 2;  // the header's two lines
  while (good < content.size()) {
    const std::size_t stop = content.find('\n', good);
    if (stop == std::string::npos) break;  // cut short by a kill: dropped
    ++line_number;
    const std::string where = "the checkpoint " + path.string() + " line " +
                              std::to_string(line_number);
    SweepRow row;
    try {
      row = DecodeSweepRow(CheckedRowText(content.substr(good, stop - good)), value_count);
    } catch (const std::invalid_argument& error) {
      throw SweepCheckpointMismatch(where + " is damaged: " + error.what() +
                                    "; delete the checkpoint to start afresh");
    }
    if (row.index >= point_count) {
      throw SweepCheckpointMismatch(where + " holds point " + std::to_string(row.index) +
                                    " of a grid of " + std::to_string(point_count));
    }
    if (seen.insert(row.index).second) rows.push_back(std::move(row));
    good = stop + 1;
  }
  return good;
}

}  // namespace

SweepCheckpoint::SweepCheckpoint(std::filesystem::path path, const std::string& fingerprint,
                                 std::size_t value_count, std::size_t point_count)
    : path_(std::move(path)) {
  const std::string header =
      std::string(kSweepCheckpointFormat) + "\n# " + OneLine(fingerprint) + "\n";
  std::error_code error;
  if (std::filesystem::exists(path_, error)) {
    const std::size_t good = ReadCheckpoint(path_, header, value_count, point_count, resumed_);
    std::filesystem::resize_file(path_, good, error);
    if (error) throw std::runtime_error("sweep checkpoint " + path_.string() +
                                        ": cannot cut its partial last line (" +
                                        error.message() + ")");
    file_ = std::fopen(path_.c_str(), "ab");
    if (!file_) throw CheckpointIoError(path_, "open for appending");
    return;
  }
  file_ = std::fopen(path_.c_str(), "wb");
  if (!file_) throw CheckpointIoError(path_, "create");
  if (std::fputs(header.c_str(), file_) < 0 || std::fflush(file_) != 0) {
    throw CheckpointIoError(path_, "write");
  }
}

SweepCheckpoint::~SweepCheckpoint() {
  if (file_) std::fclose(file_);
}

SweepCheckpoint::SweepCheckpoint(SweepCheckpoint&& other) noexcept
    : path_(std::move(other.path_)),
      file_(std::exchange(other.file_, nullptr)),
      resumed_(std::move(other.resumed_)) {}

void SweepCheckpoint::Append(const SweepRow& row) {
  const std::string line = ChecksummedLine(EncodeSweepRow(row));
  if (!file_ || std::fwrite(line.data(), 1, line.size(), file_) != line.size() ||
      std::fflush(file_) != 0) {
    throw CheckpointIoError(path_, "append");
  }
}

void SweepCheckpoint::Remove() {
  if (file_) std::fclose(file_);
  file_ = nullptr;
  std::error_code error;
  std::filesystem::remove(path_, error);
}

}  // namespace lookahead
