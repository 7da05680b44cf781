#include "app/studio/teach_job.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "core/motion/lower_case.h"

namespace styleerd::studio {

namespace fs = std::filesystem;

namespace {

bool executable(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec) && ::access(path.c_str(), X_OK) == 0;
}

// Removes the part file, the command's checkpoint of it and the temporary files of a write the
// child did not finish (every name in the folder that starts with the part file's).
void remove_part_files(const std::string& part_path) {
  const fs::path part(part_path);
  const std::string prefix = part.filename().string();
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(part.parent_path(), ec)) {
    const std::string name = e.path().filename().string();
    if (name.compare(0, prefix.size(), prefix) == 0) fs::remove(e.path(), ec);
  }
}

}  // namespace

std::string style_name_problem(const std::string& name, const std::vector<std::string>& styles) {
  if (name.empty()) return "Give the new style a name";
  if (name.size() > kMaxStyleNameLength) {
    return "The name is longer than " + std::to_string(kMaxStyleNameLength) + " characters";
  }
  for (char c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') {
      return std::string("The name may hold only letters, digits, '-' and '_' (not '") + c +
             "'), as style names are written in file names";
    }
  }
  for (const std::string& s : styles) {
    if (lower_case(s) == lower_case(name)) return "The model already has a style '" + s + "'";
  }
  return "";
}

std::string taught_model_path(const std::string& model_path, const std::string& name) {
  const fs::path model(model_path);
  return (model.parent_path() / (model.stem().string() + "_" + name + ".model")).string();
}

std::string teach_part_path(const std::string& out_path) {
  const fs::path out(out_path);
  // (Appended, not "." + name: GCC 12 warns falsely on that, -Wrestrict.)
  std::string name = ".";
  name += out.filename().string();
  name += ".teaching";
  return (out.parent_path() / name).string();
}

std::string find_offline_tools(const std::string& executable_path) {
  if (const char* env = std::getenv("STYLEERD_TRAIN"); env && *env) {
    return executable(env) ? std::string(env) : "";
  }
  std::error_code ec;
  const fs::path dir = fs::weakly_canonical(fs::path(executable_path), ec).parent_path();
  for (const fs::path& candidate :
       {dir / "styleerd-train", dir / ".." / "cli" / "styleerd-train"}) {
    if (executable(candidate)) return candidate.lexically_normal().string();
  }
  if (const char* path = std::getenv("PATH"); path && *path) {
    std::stringstream folders(path);
    for (std::string folder; std::getline(folders, folder, ':');) {
      if (!folder.empty() && executable(fs::path(folder) / "styleerd-train"))
        return (fs::path(folder) / "styleerd-train").string();
    }
  }
  return "";
}

std::vector<std::string> teach_command(const TeachRequest& r) {
  std::vector<std::string> argv = {r.tools,   "teach",
                                   "--name",  r.name,
                                   "--model", r.model_path,
                                   "-o",      teach_part_path(r.out_path),
                                   "--steps", std::to_string(r.steps)};
  if (!r.neutral_dir.empty()) {
    argv.push_back("--neutral");
    argv.push_back(r.neutral_dir);
  }
  if (r.neutral_takes > 0) {
    argv.push_back("--neutral-takes");
    argv.push_back(std::to_string(r.neutral_takes));
  }
  argv.push_back("--progress-lines");
  std::error_code ec;
  for (const std::string& clip : r.clips) argv.push_back(fs::absolute(clip, ec).string());
  return argv;
}

std::optional<TeachStep> parse_progress_line(const std::string& line) {
  std::istringstream in(line);
  std::string word, rest;
  long long step = 0, steps = 0;
  if (!(in >> word) || word != "progress" || !(in >> step >> steps) || (in >> rest)) {
    return std::nullopt;
  }
  if (steps < 1 || steps > 1000000000 || step < 0 || step > steps) return std::nullopt;
  return TeachStep{static_cast<int>(step), static_cast<int>(steps)};
}

double TeachJob::Progress::seconds_left() const {
  if (step < 2 || steps < step) return -1.0;
  return (seconds - first_step_seconds) / (step - 1) * (steps - step);
}

TeachJob::~TeachJob() {
  cancel();
  join();
}

Status TeachJob::start(TeachRequest r) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (progress_.running) return Error{"a style is being taught already"};
  }
  join();  // the last run's thread has ended; collect it
  if (r.tools.empty() || !executable(r.tools)) {
    return Error{"teaching needs the LibTorch tools (styleerd-train), which were not found" +
                 (r.tools.empty() ? std::string(" beside the editor, in ../cli/ or on $PATH")
                                  : ": " + r.tools + " is not an executable file") +
                 " (or set $STYLEERD_TRAIN)"};
  }
  if (std::string problem = style_name_problem(r.name, {}); !problem.empty()) return Error{problem};
  if (r.clips.empty()) return Error{"no clips of the new style chosen"};
  if (r.clips.size() > static_cast<size_t>(kMaxTeachClips)) {
    return Error{std::to_string(r.clips.size()) + " clips chosen; a style is taught from 1 to " +
                 std::to_string(kMaxTeachClips)};
  }
  std::error_code ec;
  for (const std::string& clip : r.clips) {
    if (!fs::is_regular_file(clip, ec)) return Error{clip + ": no such file"};
  }
  if (r.steps < 1) return Error{"the number of steps must be at least 1"};
  if (r.out_path.empty()) return Error{"no file chosen for the taught model"};
  if (fs::exists(r.out_path, ec)) {
    return Error{r.out_path +
                 " exists; choose another name or file (a taught model never "
                 "replaces a model file)"};
  }
  const fs::path out_dir = fs::absolute(r.out_path, ec).parent_path();
  if (!fs::is_directory(out_dir, ec)) {
    return Error{r.out_path + ": its folder " + out_dir.string() + " does not exist"};
  }

  request_ = std::move(r);
  part_path_ = teach_part_path(request_.out_path);
  remove_part_files(part_path_);  // a part file of a run the editor did not see end
  const std::vector<std::string> argv = teach_command(request_);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return Error{std::string("pipe: ") + std::strerror(errno)};
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return Error{std::string("cannot start styleerd-train: ") + std::strerror(errno)};
  }
  if (pid == 0) {
    // The child: only async-signal-safe calls until exec. It dies with the thread that started
    // it (the editor's main thread), and has its own process group, so a Ctrl+C meant for the
    // editor's terminal does not reach it as its own stop.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    ::setpgid(0, 0);
    ::signal(SIGINT, SIG_DFL);  // dispositions the editor ignores would stay ignored
    ::signal(SIGTERM, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, STDIN_FILENO);
    const long max_fd = ::sysconf(_SC_OPEN_MAX);
    for (int fd = 3; fd < std::min<long>(max_fd < 0 ? 1024 : max_fd, 65536); ++fd) ::close(fd);
    ::execv(args[0], args.data());
    const char message[] = "styleerd teach: cannot run styleerd-train\n";
    (void)!::write(STDERR_FILENO, message, sizeof(message) - 1);
    ::_exit(127);
  }
  ::close(fds[1]);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pid_ = pid;
    progress_ = Progress{};
    progress_.running = true;
    progress_.steps = request_.steps;
    progress_.status = "Starting styleerd-train";
    cancel_requested_ = stop_requested_ = false;
    messages_.clear();
    command_error_.clear();
    started_ = std::chrono::steady_clock::now();
  }
  thread_ = std::thread([this, fd = fds[0]] { read_child(fd); });
  return Status::Ok();
}

void TeachJob::read_child(int fd) {
  std::string pending;
  char buffer[4096];
  auto take_line = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (const std::optional<TeachStep> step = parse_progress_line(line)) {
      if (progress_.step < 1 && step->step >= 1) {
        progress_.first_step_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
      }
      progress_.step = step->step;
      progress_.steps = step->steps;
    } else if (line.find_first_not_of(" \t") != std::string::npos) {
      messages_.push_back(line);
      progress_.status = line;
      if (line.rfind("styleerd teach: ", 0) == 0) command_error_ = line.substr(16);
    }
  };
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    pending.append(buffer, static_cast<size_t>(n));
    size_t end;
    // A terminal's progress line ends in '\r'; a pipe's in '\n'.
    while ((end = pending.find_first_of("\r\n")) != std::string::npos) {
      take_line(pending.substr(0, end));
      pending.erase(0, end + 1);
    }
  }
  if (!pending.empty()) take_line(pending);
  ::close(fd);
  // Wait without reaping first, so signal_child never meets a recycled pid.
  pid_t pid;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pid = pid_;
  }
  siginfo_t info{};
  while (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT) != 0 && errno == EINTR) {
  }
  int wait_status = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    while (::waitpid(pid, &wait_status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
  }
  finish(wait_status);
}

void TeachJob::finish(int wait_status) {
  std::lock_guard<std::mutex> lock(mutex_);
  Progress& p = progress_;
  p.running = false;
  p.finished = true;
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  std::error_code ec;
  const bool exited_ok = WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0;
  const bool interrupted = WIFSIGNALED(wait_status) && WTERMSIG(wait_status) == SIGINT;
  if (cancel_requested_ || (stop_requested_ && interrupted)) {
    // (A stop before the command listens for it ends it as a cancel: nothing was taught.)
    p.cancelled = true;
  } else if (!exited_ok) {
    // The command's own message ("styleerd teach: WHY"), else how it ended.
    p.error = command_error_;
    if (p.error.empty()) {
      p.error =
          WIFSIGNALED(wait_status)
              ? "styleerd-train was killed by signal " + std::to_string(WTERMSIG(wait_status))
              : "styleerd-train exited with status " + std::to_string(WEXITSTATUS(wait_status));
    }
  } else if (!fs::is_regular_file(part_path_, ec)) {
    p.error = "styleerd-train ended without writing " + part_path_;
  } else if (::link(part_path_.c_str(), request_.out_path.c_str()) != 0) {
    // link() fails on an existing name, where rename() would replace it.
    p.error = errno == EEXIST
                  ? request_.out_path + " appeared while teaching; it was left as it was"
                  : "cannot write " + request_.out_path + ": " + std::strerror(errno);
  } else {
    p.ok = true;
    p.stopped = stop_requested_;
  }
  remove_part_files(part_path_);
}

void TeachJob::signal_child(int signal) {
  if (pid_ > 0) ::kill(pid_, signal);
}

void TeachJob::stop_and_keep() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!progress_.running || cancel_requested_) return;
  stop_requested_ = true;
  signal_child(SIGINT);
}

void TeachJob::cancel() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!progress_.running) return;
  cancel_requested_ = true;
  signal_child(SIGTERM);
}

TeachJob::Progress TeachJob::progress() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Progress p = progress_;
  if (p.running) {
    p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  }
  return p;
}

std::vector<std::string> TeachJob::messages() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  out.swap(messages_);
  return out;
}

void TeachJob::join() {
  if (thread_.joinable()) thread_.join();
}

}  // namespace styleerd::studio
