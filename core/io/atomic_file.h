// Writing a file so that a failure never leaves a partial file over a good one, and a killed
// process leaves nothing behind; reading a user's file without blocking on it.
//
// Writing: the bytes go to an unnamed temporary file in the target's folder (Linux O_TMPFILE),
// which is given the target's name only once it is complete and flushed (linkat to a
// temporary name, then rename over the target). A process killed before that leaves no file
// at all. Where the filesystem has no O_TMPFILE, the temporary file is named
// "<target>.styleerd-tmp-<pid>-<random>"; each later write to the same folder removes such
// files whose process no longer runs (or that are over a day old).
#pragma once

#include <cstdint>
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

// How write_file_atomically makes its temporary file; kNamed only for tests of the fallback.
enum class TempFileKind { kUnnamedWhereSupported, kNamed };
Status write_file_atomically(const std::string& path,
                             const std::function<Status(std::ostream&)>& write, TempFileKind kind);

// The part of a temporary file's name after the target's name.
inline constexpr std::string_view kTempFileMarker = ".styleerd-tmp-";

// The largest file read_file_bytes reads (1 GiB): well above a 100k-frame, 500-joint BVH.
inline constexpr uint64_t kMaxInputFileBytes = uint64_t{1} << 30;

// Reads a whole regular file. A folder, FIFO, device or socket is refused without blocking,
// as is a file larger than max_bytes; errors name the path.
Result<std::string> read_file_bytes(const std::string& path,
                                    uint64_t max_bytes = kMaxInputFileBytes);

// Is path a regular file (after following symlinks)? Else an error naming it.
Status check_regular_file(const std::string& path);

}  // namespace styleerd
