#include "core/io/atomic_file.h"

#include "core/io/file_safety.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <random>
#include <sstream>
#include <streambuf>
#include <vector>

namespace styleerd {

namespace {

namespace fs = std::filesystem;

// A temporary file older than this is stale even if a process with its pid runs (pids are
// reused).
constexpr auto kStaleAge = std::chrono::hours(24);

std::string errno_text(int error) { return std::strerror(error); }

// "<path>.styleerd-tmp-<pid>-<random hex>": the pid says whether its writer still runs.
std::string temporary_name(const std::string& path) {
  std::random_device device;
  std::ostringstream name;
  name << path << kTempFileMarker << ::getpid() << '-' << std::hex << device();
  return name.str();
}

// The pid in a temporary file's name, or -1 when the name is not one of ours.
pid_t temp_file_pid(const std::string& filename) {
  const size_t marker = filename.rfind(kTempFileMarker);
  if (marker == std::string::npos || marker == 0) return -1;
  const std::string rest = filename.substr(marker + kTempFileMarker.size());
  const size_t dash = rest.find('-');
  if (dash == 0 || dash == std::string::npos || dash + 1 == rest.size()) return -1;
  pid_t pid = 0;
  for (size_t i = 0; i < dash; ++i) {
    if (rest[i] < '0' || rest[i] > '9' || pid > 100'000'000) return -1;
    pid = pid * 10 + (rest[i] - '0');
  }
  for (size_t i = dash + 1; i < rest.size(); ++i) {
    if (!std::isxdigit(static_cast<unsigned char>(rest[i]))) return -1;
  }
  return pid;
}

// Removes the temporary files in folder that a killed writer left: their process no longer
// runs, or they are over a day old.
void remove_stale_temp_files(const fs::path& folder) {
  std::error_code error;
  fs::directory_iterator it(folder, error);
  if (error) return;
  const auto now = fs::file_time_type::clock::now();
  for (; it != fs::directory_iterator(); it.increment(error)) {
    if (error) return;
    const pid_t pid = temp_file_pid(it->path().filename().string());
    if (pid <= 0 || !it->is_regular_file(error)) continue;
    const bool gone = ::kill(pid, 0) != 0 && errno == ESRCH;
    const auto written = it->last_write_time(error);
    if (gone || (!error && now - written > kStaleAge)) fs::remove(it->path(), error);
  }
}

// Output to a file descriptor, buffered; remembers the first write error.
class FdStreamBuf : public std::streambuf {
 public:
  explicit FdStreamBuf(int fd) : fd_(fd), buffer_(1 << 16) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (sync() != 0) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }

  int sync() override {
    const char* p = pbase();
    while (p < pptr()) {
      const ssize_t written = ::write(fd_, p, static_cast<size_t>(pptr() - p));
      if (written < 0) {
        if (errno == EINTR) continue;
        if (error_ == 0) error_ = errno;
        return -1;
      }
      p += written;
    }
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return 0;
  }

 private:
  int fd_;
  int error_ = 0;
  std::vector<char> buffer_;
};

// Is O_TMPFILE + linkat usable for this folder? Needs /proc/self/fd to give the file a name.
bool unnamed_temp_possible() {
#ifdef O_TMPFILE
  return ::access("/proc/self/fd", X_OK) == 0;
#else
  return false;
#endif
}

}  // namespace

Status write_file_atomically(const std::string& path,
                             const std::function<Status(std::ostream&)>& write, TempFileKind kind) {
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (target.has_parent_path() && !fs::is_directory(target.parent_path())) {
    return Error{path + ": folder '" + target.parent_path().string() + "' does not exist"};
  }
  if (fs::is_directory(target)) return Error{path + ": is a folder"};
  remove_stale_temp_files(folder);

  int fd = -1;
  std::string named;  // the temporary file's name, once it has one
#ifdef O_TMPFILE
  if (kind == TempFileKind::kUnnamedWhereSupported && unnamed_temp_possible()) {
    fd = ::open(folder.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
  }
#endif
  if (fd < 0) {
    named = temporary_name(path);
    fd = ::open(named.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) return Error{path + ": cannot write here (" + errno_text(errno) + ")"};
  }
  auto discard = [&](Status status) {
    ::close(fd);
    if (!named.empty()) ::unlink(named.c_str());
    return status;
  };

  Status status;
  {
    FdStreamBuf buffer(fd);
    std::ostream out(&buffer);
    status = write(out);
    out.flush();
    if (status.ok() && (!out || buffer.error() != 0)) {
      status = Error{path + ": write failed (" +
                     errno_text(buffer.error() != 0 ? buffer.error() : EIO) + ")"};
    }
  }
  if (!status.ok()) return discard(status);
  if (named.empty()) {
    // The complete file gets a name of its own first; rename then replaces the target in one
    // step, which linkat cannot do.
    named = temporary_name(path);
    const std::string self = "/proc/self/fd/" + std::to_string(fd);
    if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, named.c_str(), AT_SYMLINK_FOLLOW) != 0) {
      // A filesystem that makes unnamed files but cannot link them: write again, named.
      named.clear();
      ::close(fd);
      return write_file_atomically(path, write, TempFileKind::kNamed);
    }
  }
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(named.c_str());
    return Error{path + ": write failed (" + errno_text(error) + ")"};
  }
  if (::rename(named.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(named.c_str());
    return Error{path + ": cannot replace the file (" + errno_text(error) + ")"};
  }
  return Status::Ok();
}

Status write_file_atomically(const std::string& path,
                             const std::function<Status(std::ostream&)>& write) {
  return write_file_atomically(path, write, TempFileKind::kUnnamedWhereSupported);
}

Status write_file_atomically(const std::string& path, std::string_view bytes) {
  return write_file_atomically(path, [bytes](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return Status::Ok();
  });
}

namespace {

// The error for a file that is not a regular file, or "" when it is one.
std::string file_type_problem(const std::string& path, const struct stat& info) {
  if (S_ISDIR(info.st_mode)) return path + ": is a folder, not a file";
  if (!S_ISREG(info.st_mode)) {
    return path + ": is not a regular file (a FIFO, device or socket), so it is not read";
  }
  return {};
}

}  // namespace

Status check_regular_file(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    return Error{path + ": cannot open (" + errno_text(errno) + ")"};
  }
  if (std::string problem = file_type_problem(path, info); !problem.empty()) {
    return Error{problem};
  }
  return Status::Ok();
}

Result<std::string> read_file_bytes(const std::string& path, uint64_t max_bytes) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer forever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return Error{path + ": cannot open (" + errno_text(errno) + ")"};
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0) return Error{path + ": cannot read (" + errno_text(errno) + ")"};
  if (std::string problem = file_type_problem(path, info); !problem.empty()) {
    return Error{problem};
  }
  const uint64_t size = static_cast<uint64_t>(info.st_size);
  if (size > max_bytes) {
    return Error{path + ": is " + std::to_string(size) + " bytes, more than the " +
                 std::to_string(max_bytes) + " this reader accepts"};
  }
  std::string bytes(static_cast<size_t>(size), '\0');
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return Error{path + ": read failed (" + errno_text(errno) + ")"};
    if (n == 0) break;  // the file shrank while being read
    done += static_cast<size_t>(n);
  }
  bytes.resize(done);
  return bytes;
}

Result<std::string> read_file_bytes(const std::string& path) {
  return read_file_bytes(path, kMaxInputFileBytes);
}

}  // namespace styleerd
