#pragma once
/// @file
/// Counts every heap allocation of the test executable that links allocation_counter.cc: it
/// replaces malloc, calloc, realloc and free (glibc's __libc_* functions do the work), so
/// operator new (which calls malloc) and Eigen's dynamic matrices (which call malloc directly)
/// are both seen. Only for STANDALONE test executables (lookahead_add_test ... SOURCES
/// test_utilities/allocation_counter), and not in sanitizer builds, whose runtime replaces
/// malloc itself.

namespace lookahead::test {

/// Allocations (malloc, calloc, realloc calls) since the program started.
long AllocationCount();

/// Makes `pointer` escape into another translation unit, so that the compiler cannot elide the
/// allocation behind it (C++14 lets it drop a new / delete pair whose memory it can see unused;
/// Clang does, for a short std::string).
void Escape(const void* pointer);

}  // namespace lookahead::test
