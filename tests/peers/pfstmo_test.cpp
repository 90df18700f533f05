#include <gtest/gtest.h>
TEST(Pfstmo, Placeholder) {}
