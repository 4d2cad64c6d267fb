// PLACEHOLDER: not yet written.
#include <gtest/gtest.h>
