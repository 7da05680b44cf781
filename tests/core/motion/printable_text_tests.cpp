// Tests of core/motion/printable_text.cpp.
#include "core/motion/printable_text.h"

#include <string>

#include <catch2/catch.hpp>

namespace styleerd {

using namespace std::string_literals;

TEST_CASE("printable_text escapes control characters, NUL and invalid UTF-8", "[printable]") {
  // A joint name that would clear the terminal and set its title.
  CHECK(printable_text("Hips\x1b[2J\x1b]0;owned\x07") == "Hips\\x1b[2J\\x1b]0;owned\\x07");
  CHECK(printable_text("a\0b"s) == "a\\x00b");  // not cut at the NUL
  CHECK(printable_text("tab\there\r\n") == "tab\\x09here\\x0d\\x0a");
  CHECK(printable_text("\x7f") == "\\x7f");
  CHECK(printable_text("H\xe9"
                       "ad") == "H\\xe9ad");                            // Latin-1, not UTF-8
  CHECK(printable_text("\xc0\xaf") == "\\xc0\\xaf");                    // overlong '/'
  CHECK(printable_text("\xed\xa0\x80") == "\\xed\\xa0\\x80");           // a UTF-16 surrogate
  CHECK(printable_text("\xf4\x90\x80\x80") == "\\xf4\\x90\\x80\\x80");  // past U+10FFFF
  CHECK(printable_text("\xe2\x82") == "\\xe2\\x82");                    // cut short
  CHECK(printable_text("\xc2\x9b"
                       "31m") == "\\u009b31m");  // C1 CSI
  CHECK(printable_text("abc\xe2\x80\xae"
                       "txt.exe") == "abc\\u202etxt.exe");  // right-to-left override
}

TEST_CASE("printable_text keeps printable ASCII and valid UTF-8, and is idempotent",
          "[printable]") {
  for (const std::string text :
       {"LeftUpLeg", "mixamorig:Hips", "Gelenk \xc3\xa4\xc3\xb6\xc3\xbc",
        "\xe9\xaa\xa8\xe7\x9b\x86", "\xf0\x9f\xa6\xb4 bone", "back\\slash", ""}) {
    CHECK(printable_text(text) == text);
  }
  const std::string hostile = "x\x1b[31m\xff\0y"s;
  CHECK(printable_text(printable_text(hostile)) == printable_text(hostile));
}

TEST_CASE("is_valid_utf8 tells UTF-8 from other bytes", "[printable]") {
  CHECK(is_valid_utf8(""));
  CHECK(is_valid_utf8("Hips \xc3\xa4 \xf0\x9f\xa6\xb4 \x1b"));  // controls are valid UTF-8
  CHECK_FALSE(
      is_valid_utf8("H\xe9"
                    "ad"));
  CHECK_FALSE(is_valid_utf8("\xc0\xaf"));
  CHECK_FALSE(is_valid_utf8("\xed\xa0\x80"));
  CHECK_FALSE(is_valid_utf8("\xe2\x82"));
}

}  // namespace styleerd
