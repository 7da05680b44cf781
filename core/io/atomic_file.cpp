#include "core/io/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace styleerd {

namespace {

std::string temporary_name(const std::string& path) {
  std::random_device device;
  std::ostringstream name;
  name << path << ".tmp-" << std::hex << device();
  return name.str();
}

}  // namespace

Status write_file_atomically(const std::string& path,
                             const std::function<Status(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.has_parent_path() && !fs::is_directory(target.parent_path())) {
    return Error{path + ": folder '" + target.parent_path().string() + "' does not exist"};
  }
  if (fs::is_directory(target)) return Error{path + ": is a folder"};
  const std::string temp = temporary_name(path);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) return Error{path + ": cannot write here (" + std::strerror(errno) + ")"};
    Status status = write(out);
    out.flush();
    if (status.ok() && !out) status = Error{path + ": write failed (disk full?)"};
    out.close();
    if (!status.ok()) {
      std::error_code ignored;
      fs::remove(temp, ignored);
      return status;
    }
  }
  std::error_code error;
  fs::rename(temp, target, error);
  if (error) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    return Error{path + ": cannot replace the file (" + error.message() + ")"};
  }
  return Status::Ok();
}

Status write_file_atomically(const std::string& path, std::string_view bytes) {
  return write_file_atomically(path, [bytes](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return Status::Ok();
  });
}

Result<std::string> read_file_bytes(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::is_directory(path, error)) return Error{path + ": is a folder, not a file"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open (" + std::strerror(errno) + ")"};
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) return Error{path + ": read failed"};
  return bytes.str();
}

}  // namespace styleerd
