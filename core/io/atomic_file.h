// Writing a file so that a failure never leaves a partial file over a good one: the bytes go
// to a temporary file in the same folder, which is renamed over the target only once it is
// complete and flushed.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <string_view>

#include "core/motion/result.h"

namespace styleerd {

// Writes bytes to path atomically. Errors name the path.
Status write_file_atomically(const std::string& path, std::string_view bytes);

// Calls write(stream) on a temporary file, then renames it to path. If write returns a
// failed Status or the stream fails, the temporary file is removed and the target untouched.
Status write_file_atomically(const std::string& path,
                             const std::function<Status(std::ostream&)>& write);

// Reads a whole file; the error names the path.
Result<std::string> read_file_bytes(const std::string& path);

}  // namespace styleerd
