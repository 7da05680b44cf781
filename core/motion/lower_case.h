// ASCII lower case, for the case-insensitive comparisons of file names, extensions, labels and
// style names. Only A-Z change; every other byte (UTF-8 included) passes unchanged, whatever the
// C locale is.
#pragma once

#include <string>
#include <string_view>

namespace styleerd {

std::string lower_case(std::string_view text);

}  // namespace styleerd
