#pragma once
/// @file
/// A short digest of a text (a case file's fingerprint, a checkpoint row's checksum, a long
/// file name's suffix).

#include <string>

namespace lookahead {

/// The FNV-1a 64-bit hash of `text` as 16 hexadecimal digits: a short digest of a case file
/// for a fingerprint and a checkpoint row's checksum (not a cryptographic hash: it tells sweeps
/// apart and finds edited or corrupted rows, it does not stand up to a forger).
std::string SweepTextDigest(const std::string& text);

}  // namespace lookahead
