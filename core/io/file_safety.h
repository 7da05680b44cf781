// What atomic_file.h's functions guarantee against killed processes and hostile paths, and
// the knobs behind them (issue 16).
//
// Writing: the bytes go to an unnamed temporary file in the target's folder (Linux O_TMPFILE),
// which is given a name only once it is complete and flushed (linkat to a temporary name,
// then rename over the target). A process killed before that leaves no file at all. Where the
// filesystem has no O_TMPFILE, the temporary file is named "<target>.styleerd-tmp-<pid>-<hex>";
// each later write to the same folder removes such files whose process no longer runs (or
// that are over a day old).
// Reading: read_file_bytes refuses a folder, FIFO, device or socket at once (a FIFO would
// block forever) and a file over kMaxInputFileBytes.
#pragma once

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>

#include "core/io/atomic_file.h"

namespace styleerd {

// How write_file_atomically makes its temporary file; kNamed only for tests of the fallback.
enum class TempFileKind { kUnnamedWhereSupported, kNamed };
Status write_file_atomically(const std::string& path,
                             const std::function<Status(std::ostream&)>& write, TempFileKind kind);

// The part of a temporary file's name after the target's name.
inline constexpr std::string_view kTempFileMarker = ".styleerd-tmp-";

// The largest file read_file_bytes(path) reads (1 GiB): well above a 100k-frame, 500-joint BVH.
inline constexpr uint64_t kMaxInputFileBytes = uint64_t{1} << 30;

// read_file_bytes with another size limit.
Result<std::string> read_file_bytes(const std::string& path, uint64_t max_bytes);

// Is path a regular file (after following symlinks)? Else an error naming it.
Status check_regular_file(const std::string& path);

}  // namespace styleerd
