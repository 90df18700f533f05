#include <gtest/gtest.h>
TEST(LuminanceHdr, Placeholder) {}
