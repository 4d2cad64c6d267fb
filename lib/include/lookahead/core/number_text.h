#pragma once
/// @file
/// The one syntax check of a number given as text (a flag, a sweep grid value, a settings
/// value): every front-end refuses the same texts with the same words.

#include <string>

namespace lookahead {

/// The kind of number a text must be.
enum class NumberKind {
  kReal,      ///< a finite double
  kInteger,   ///< a signed integer
  kUnsigned,  ///< an integer >= 0, written without a sign
};

/// A decimal number, optionally signed ("-" only for kInteger and kReal), with fraction and
/// exponent for kReal only. Refused: empty text, leading or trailing spaces or junk,
/// hexadecimal, nan, inf, and values out of the double's range (1e999, 1e-999) or of int64 /
/// uint64. Returns "" when `text` is good, else what is wrong, e.g. "\"0x10\" is not a decimal
/// number" (long text is shortened to 40 characters).
std::string CheckNumberText(const std::string& text, NumberKind kind);

}  // namespace lookahead
