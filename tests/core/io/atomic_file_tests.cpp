// Tests of core/io/atomic_file.cpp: atomic writes that a killed process cannot leave behind,
// and reading that refuses what is not a regular file.
#include "core/io/atomic_file.h"

#include "core/io/file_safety.h"

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <catch2/catch.hpp>

#include "tests/test_paths.h"

namespace styleerd {
namespace {

namespace fs = std::filesystem;
using test::temp_dir;

std::set<std::string> folder_names(const fs::path& dir) {
  std::set<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    names.insert(entry.path().filename().string());
  }
  return names;
}

// A child process that starts writing `path` (1 MiB, then waits) and is killed with SIGKILL
// while the write is unfinished.
void kill_writer_mid_write(const std::string& path, TempFileKind kind) {
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    ::close(ready[0]);
    (void)write_file_atomically(
        path,
        [&](std::ostream& out) {
          const std::string chunk(1 << 20, 'x');
          out.write(chunk.data(), static_cast<std::streamsize>(chunk.size()));
          out.flush();
          const char byte = 1;
          (void)!::write(ready[1], &byte, 1);
          ::pause();  // killed here, mid-write
          return Status::Ok();
        },
        kind);
    ::_exit(0);
  }
  ::close(ready[1]);
  char byte = 0;
  REQUIRE(::read(ready[0], &byte, 1) == 1);
  ::close(ready[0]);
  REQUIRE(::kill(child, SIGKILL) == 0);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFSIGNALED(status));
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Invalid input first

TEST_CASE("read_file_bytes refuses folders, FIFOs and files over the limit without blocking",
          "[atomic_file]") {
  const fs::path dir = temp_dir("atomic-read");
  CHECK(read_file_bytes((dir / "missing.bvh").string()).error().find("missing.bvh: cannot open") !=
        std::string::npos);
  CHECK(read_file_bytes(dir.string()).error().find("is a folder") != std::string::npos);

  const std::string fifo = (dir / "x.bvh").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // Opening a FIFO with no writer would block forever; it is refused at once instead.
  const Result<std::string> from_fifo = read_file_bytes(fifo);
  REQUIRE_FALSE(from_fifo.ok());
  CHECK(from_fifo.error().find(fifo + ": is not a regular file") == 0);
  CHECK(check_regular_file(fifo).error().find("is not a regular file") != std::string::npos);
  CHECK(read_file_bytes("/dev/zero").error().find("is not a regular file") != std::string::npos);

  const std::string big = (dir / "big.bvh").string();
  std::ofstream(big) << std::string(1000, 'a');
  CHECK(read_file_bytes(big, 999).error().find("1000 bytes, more than the 999") !=
        std::string::npos);
  REQUIRE(read_file_bytes(big, 1000).ok());
  CHECK(read_file_bytes(big, 1000)->size() == 1000);
  CHECK(check_regular_file(big).ok());
}

TEST_CASE("write_file_atomically: errors name the path, a failed write keeps the old file",
          "[atomic_file]") {
  const fs::path dir = temp_dir("atomic-errors");
  CHECK(write_file_atomically((dir / "no/such/out.bvh").string(), "x")
            .error()
            .find("does not exist") != std::string::npos);
  CHECK(write_file_atomically(dir.string(), "x").error().find("is a folder") != std::string::npos);
  const std::string out = (dir / "out.bvh").string();
  REQUIRE(write_file_atomically(out, "old").ok());
  for (TempFileKind kind : {TempFileKind::kUnnamedWhereSupported, TempFileKind::kNamed}) {
    const Status failed = write_file_atomically(
        out,
        [](std::ostream& stream) {
          stream << "half of a new file";
          return Status(Error{"the writer gave up"});
        },
        kind);
    CHECK(failed.error() == "the writer gave up");
    CHECK(*read_file_bytes(out) == "old");
    CHECK(folder_names(dir) == std::set<std::string>{"out.bvh"});
  }
}

// ---------------------------------------------------------------------------------------
// Values

TEST_CASE("write_file_atomically replaces the target whole, with either kind of temporary file",
          "[atomic_file]") {
  const fs::path dir = temp_dir("atomic-write");
  const std::string out = (dir / "out.glb").string();
  for (TempFileKind kind : {TempFileKind::kUnnamedWhereSupported, TempFileKind::kNamed}) {
    const std::string text = kind == TempFileKind::kNamed ? "named" : "unnamed";
    REQUIRE(write_file_atomically(
                out, [&](std::ostream& stream) { return stream << text, Status::Ok(); }, kind)
                .ok());
    CHECK(*read_file_bytes(out) == text);
    CHECK(folder_names(dir) == std::set<std::string>{"out.glb"});
  }
  // Larger than the stream's buffer.
  const std::string big(300'000, 'q');
  REQUIRE(write_file_atomically(out, big).ok());
  CHECK(*read_file_bytes(out) == big);
}

TEST_CASE("A writer killed mid-write leaves the old file and, after the next write, nothing else",
          "[atomic_file]") {
  const fs::path dir = temp_dir("atomic-kill");
  const std::string out = (dir / "out.glb").string();
  REQUIRE(write_file_atomically(out, "old").ok());

  // O_TMPFILE (the filesystem of the temp folder supports it on Linux): nothing is left at all.
  kill_writer_mid_write(out, TempFileKind::kUnnamedWhereSupported);
  CHECK(*read_file_bytes(out) == "old");
  CHECK(folder_names(dir) == std::set<std::string>{"out.glb"});

  // The named fallback leaves a recognizable file, which the next write there removes.
  kill_writer_mid_write(out, TempFileKind::kNamed);
  CHECK(*read_file_bytes(out) == "old");
  const std::set<std::string> left = folder_names(dir);
  REQUIRE(left.size() == 2);
  const std::string leftover = *std::next(left.begin());
  CHECK(leftover.find("out.glb" + std::string(kTempFileMarker)) == 0);
  CHECK(fs::file_size(dir / leftover) == (1u << 20));
  REQUIRE(write_file_atomically((dir / "other.bvh").string(), "new").ok());
  CHECK(folder_names(dir) == std::set<std::string>{"other.bvh", "out.glb"});
}

TEST_CASE("Only stale temporary files of ours are removed", "[atomic_file]") {
  const fs::path dir = temp_dir("atomic-stale");
  // A process that has exited: its pid runs nothing now.
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) ::_exit(0);
  REQUIRE(::waitpid(child, nullptr, 0) == child);
  const std::string dead = "a.bvh" + std::string(kTempFileMarker) + std::to_string(child) + "-1f";
  const std::string alive =
      "b.bvh" + std::string(kTempFileMarker) + std::to_string(::getpid()) + "-2e";
  const std::string not_ours = "notes" + std::string(kTempFileMarker) + "readme";
  for (const std::string& name : {dead, alive, not_ours}) std::ofstream(dir / name) << "x";
  REQUIRE(write_file_atomically((dir / "c.bvh").string(), "c").ok());
  CHECK(folder_names(dir) == std::set<std::string>{alive, not_ours, "c.bvh"});
}

}  // namespace styleerd
