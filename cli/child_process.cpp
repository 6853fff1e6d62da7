#include "child_process.hpp"

#include "commands.hpp"

#include "certnav/lib/input_error.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <thread>

extern char** environ;

namespace certnav::cli {
namespace fs = std::filesystem;

// Output to a log beside the run directory (the run directory holds only what its manifest lists).
int run_child(const std::vector<std::string>& args, const fs::path& log, double cap_s,
              const std::vector<std::string>& environment) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  // The child dies with this process (cli/main.cpp reads the variable): a killed sweep must not leave
  // runs writing into directories its resumed sweep starts afresh.
  std::vector<std::string> env_strings{fmt::format("{}={}", kParentVariable, getpid())};
  env_strings.insert(env_strings.end(), environment.begin(), environment.end());
  const auto replaced = [&](std::string_view entry) {
    for (std::size_t k = 0; k < environment.size() + 1; ++k) {
      const std::string_view name(env_strings[k].data(), env_strings[k].find('=') + 1);
      if (entry.rfind(name, 0) == 0) return true;
    }
    return false;
  };
  for (char** e = environ; *e != nullptr; ++e) {
    if (!replaced(*e)) env_strings.emplace_back(*e);
  }
  std::vector<char*> env;
  for (std::string& e : env_strings) env.push_back(e.data());
  env.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, args[0].c_str(), &actions, nullptr, argv.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw std::runtime_error(fmt::format("cannot start {}: {}", args[0], std::strerror(spawned)));
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > cap_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

namespace {

// The certnav libraries this process has mapped (/proc/self/maps), by their files' paths.
std::vector<fs::path> loaded_certnav_libraries() {
  std::ifstream maps("/proc/self/maps");
  std::vector<fs::path> found;
  std::string line;
  while (std::getline(maps, line)) {
    const std::size_t slash = line.find('/');
    if (slash == std::string::npos) continue;
    const fs::path file(line.substr(slash));
    if (file.filename().string().rfind("libcertnav_", 0) == 0 &&
        std::find(found.begin(), found.end(), file) == found.end()) {
      found.push_back(file);
    }
  }
  return found;
}

// Copies left by sweeps that were killed (their destructor never ran): each copy names its owner in
// `owner`; one whose owner no longer exists is removed.
void remove_orphaned_copies() {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(fs::temp_directory_path(), error)) {
    if (entry.path().filename().string().rfind("certnav-program-", 0) != 0) continue;
    std::ifstream owner(entry.path() / "owner");
    long pid = 0;
    if (owner >> pid && pid > 0 && kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
      fs::remove_all(entry.path(), error);
  }
}

}  // namespace

DirectoryLock::DirectoryLock(const fs::path& dir, const std::string& field)
    : fd_(open((dir / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
  if (fd_ < 0) throw InputError(dir.string(), field, "a directory this user can write", std::strerror(errno));
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    close(fd_);
    throw InputError(dir.string(), field,
                     "a directory no other certnav process is writing (another one holds its .lock)");
  }
}

DirectoryLock::~DirectoryLock() { close(fd_); }

ProgramSnapshot::ProgramSnapshot() {
  remove_orphaned_copies();
  std::string pattern = (fs::temp_directory_path() / "certnav-program-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr)
    throw std::runtime_error(fmt::format("cannot create {}: {}", pattern, std::strerror(errno)));
  dir_ = pattern;
  std::ofstream(dir_ / "owner") << getpid() << "\n";
  fs::copy_file("/proc/self/exe", dir_ / "certnav");
  fs::permissions(dir_ / "certnav", fs::perms::owner_all);
  for (const fs::path& library : loaded_certnav_libraries()) {
    // libcertnav_x.so.0.1.0, and the shorter names the executable may ask for (its soname among them)
    std::string name = library.filename().string();
    fs::copy_file(library, dir_ / name);
    for (std::size_t dot = name.rfind('.');
         dot != std::string::npos && name.substr(0, dot).find(".so") != std::string::npos; dot = name.rfind('.')) {
      const std::string shorter = name.substr(0, dot);
      if (!fs::exists(dir_ / shorter)) fs::create_symlink(library.filename(), dir_ / shorter);
      name = shorter;
    }
  }
}

ProgramSnapshot::~ProgramSnapshot() {
  std::error_code ignored;
  fs::remove_all(dir_, ignored);
}

std::vector<std::string> ProgramSnapshot::environment() const {
  const char* inherited = std::getenv("LD_LIBRARY_PATH");
  const std::string path = inherited != nullptr && *inherited != '\0' ? dir_.string() + ":" + inherited : dir_.string();
  return {"LD_LIBRARY_PATH=" + path, "CERTNAV_SCENES=" + scenes_dir()};
}

}  // namespace certnav::cli
