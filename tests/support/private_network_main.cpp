// The main of test programs that talk to cameras: every test inside a network namespace of the
// program's own (support/private_network.hpp).
#include <gtest/gtest.h>

#include "support/private_network.hpp"

int main(int argc, char** argv) {
  swh::testing::enter_private_network(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
