#include "core/motion/lower_case.h"

#include <catch2/catch.hpp>

namespace styleerd {
namespace {

TEST_CASE("lower_case lowers A-Z and passes every other byte unchanged") {
  CHECK(lower_case("") == "");
  CHECK(lower_case("Dataset-2_Walk_ELDERLY_011.BVH") == "dataset-2_walk_elderly_011.bvh");
  CHECK(lower_case("already lower 0123 -_.@[`{") == "already lower 0123 -_.@[`{");
  // UTF-8 letters are not ASCII: "ÉLAN" keeps its É (0xC3 0x89), the rest is lowered.
  CHECK(lower_case("\xC3\x89LAN") == "\xC3\x89lan");
  // Bytes that would be letters in a Latin-1 locale stay as they are.
  CHECK(lower_case(std::string("\xC0\xDE", 2)) == std::string("\xC0\xDE", 2));
  // A NUL inside the text is kept, and what follows it lowered.
  CHECK(lower_case(std::string("A\0B", 3)) == std::string("a\0b", 3));
}

}  // namespace
}  // namespace styleerd
