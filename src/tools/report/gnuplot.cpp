#include "motioncue/tools/gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <vector>

extern char** environ;

namespace motioncue::report {

namespace fs = std::filesystem;

namespace {

// Runs gnuplot with `args` (argv[1..]) in `dir` (empty: this folder), its output to
// /dev/null when `quiet`. posix_spawnp: PATH is searched by the C library, and the child
// runs nothing of ours between fork and exec (the replay calls this from worker threads).
// Returns the spawn error (0: spawned) and sets `status` to waitpid's.
int spawn_gnuplot(const fs::path& dir, const std::vector<std::string>& args, bool quiet, int& status) {
  std::vector<char*> argv;
  std::string name = "gnuplot";
  argv.push_back(name.data());
  std::vector<std::string> a = args;
  for (std::string& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!dir.empty()) posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  }
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return rc;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return errno;
  }
  return 0;
}

}  // namespace

bool gnuplot_available() {
  int status = 0;
  return spawn_gnuplot({}, {"--version"}, /*quiet=*/true, status) == 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

std::string gp_quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string run_gnuplot(const fs::path& script_path, const std::string& script) {
  {
    std::ofstream f(script_path);
    f << script;
    if (!f) return "cannot write " + script_path.string();
  }
  int status = 0;
  const int rc = spawn_gnuplot(script_path.parent_path(), {script_path.filename().string()}, /*quiet=*/false, status);
  if (rc == ENOENT) return "gnuplot is not installed (scripts/setup.sh installs gnuplot-nox)";
  if (rc != 0) return "cannot start gnuplot: " + std::string(std::strerror(rc));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return "gnuplot failed on " + script_path.string() + " (exit status " +
           std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
  return {};
}

}  // namespace motioncue::report
