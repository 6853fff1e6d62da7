#pragma once
// A child process of this program with a wall-clock cap: `certnav bench` and `certnav falsify` run
// each simulation as a child `certnav simulate` (isolation: a crash or a kill costs that run only, and
// OMPL's process-wide seed stays per run, so results do not depend on the scheduling).

#include <filesystem>
#include <string>
#include <vector>

namespace certnav::cli {

/// \brief Spawns `args` (args[0] the program), stdout and stderr to `log`; the child dies with this process.
/// `environment` ("NAME=value") is added to this process's, replacing entries of the same names.
/// Returns its exit code, 128 + the signal that ended it, or −1 when it was killed after `cap_s` wall seconds.
int run_child(const std::vector<std::string>& args, const std::filesystem::path& log, double cap_s,
              const std::vector<std::string>& environment = {});

/// \brief An exclusive lock on `dir` (flock on dir/.lock) for as long as it lives, so that one sweep at a
/// time writes a directory: two sweeps in one directory (the first not yet dead when the second began)
/// removed each other's runs between a run and its check and mixed their records. InputError naming `field`
/// when another process holds it; the lock dies with its process.
class DirectoryLock {
 public:
  DirectoryLock(const std::filesystem::path& dir, const std::string& field);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

/// \brief This program and the certnav libraries it has loaded, copied into a private directory for as long
/// as a sweep lasts. Children run the copy with LD_LIBRARY_PATH naming the directory (the loader searches it
/// before the build tree's RUNPATH), so rebuilding or reinstalling certnav during a sweep cannot reach them:
/// /proc/self/exe pinned the executable, but its libraries were loaded by path, and a rebuild mid-sweep
/// mixed versions (children crashed at start, or ran new code silently). Removed when destroyed; copies
/// whose owner died without removing its copy (a killed sweep) are removed by the next one.
class ProgramSnapshot {
 public:
  ProgramSnapshot();
  ~ProgramSnapshot();
  ProgramSnapshot(const ProgramSnapshot&) = delete;
  ProgramSnapshot& operator=(const ProgramSnapshot&) = delete;

  /// \brief The copy of the executable (a child's args[0]).
  [[nodiscard]] std::string program() const { return (dir_ / "certnav").string(); }
  /// \brief What a child of the copy needs: LD_LIBRARY_PATH, and CERTNAV_SCENES (this program's bundled
  /// scenes, which the copy cannot find from where it lies).
  [[nodiscard]] std::vector<std::string> environment() const;

 private:
  std::filesystem::path dir_;
};

}  // namespace certnav::cli
