#pragma once
/// @file
/// File names derived from labels: "T = 0.15, alpha = 20" -> "T0.15_alpha20", bounded in
/// length so that any label (a case file's `label` may be thousands of characters) gives a
/// name the file system takes, with the temporary names of atomic writes around it.

#include <cstddef>
#include <string>

namespace lookahead {

/// The longest slug FileNameSlug returns: with ".csv" and the temporary prefix and suffix of
/// MakeTemporaryPath it stays far below the 255 bytes of a file name.
inline constexpr std::size_t kMaxFileNameSlugLength = 96;

/// Letters, digits, '.' and '-' of `label` kept; ',', ';', '(' and ')' become one '_' (none at
/// the end); everything else dropped; "case" when nothing is left. A slug longer than
/// kMaxFileNameSlugLength is cut to its first kMaxFileNameSlugLength - 17 characters followed
/// by "_" and the first 16 hexadecimal digits of the FNV-1a hash of the whole label, so that two
/// long labels with the same beginning still give two names.
std::string FileNameSlug(const std::string& label);

}  // namespace lookahead
