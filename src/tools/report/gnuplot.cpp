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
// /dev/null when `quiet`, else its standard error to `err_file` where given. posix_spawnp:
// PATH is searched by the C library, and the child runs nothing of ours between fork and exec
// (the replay calls this from worker threads). Returns the spawn error (0: spawned) and sets
// `status` to waitpid's.
int spawn_gnuplot(const fs::path& dir, const std::vector<std::string>& args, bool quiet, int& status,
                  const fs::path& err_file = {}) {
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
  } else if (!err_file.empty()) {
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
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

// The first lines of gnuplot's messages (its errors name the script's line), for the report.
std::string first_lines(const fs::path& file, int n) {
  std::ifstream f(file);
  std::string line, out;
  for (int kept = 0; kept < n && std::getline(f, line);) {
    if (line.empty()) continue;
    out += (out.empty() ? "" : " / ") + line;
    ++kept;
  }
  return out;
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
  // gnuplot's messages go to SCRIPT.log, not to the terminal: its warnings on a flat series
  // ("empty y range", an axis the drive never moves) are noise in a replay's output. Removed
  // when gnuplot succeeds; on failure kept, and its first lines are in the message.
  fs::path log = script_path;
  log += ".log";
  int status = 0;
  const int rc = spawn_gnuplot(script_path.parent_path(), {script_path.filename().string()}, /*quiet=*/false, status, log);
  if (rc == 0 && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {  // gnuplot ran and failed: keep its log
    const std::string what = first_lines(log, 3);
    return "gnuplot failed on " + script_path.string() + " (exit status " +
           std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")" +
           (what.empty() ? std::string() : ": " + what + " (all of it in " + log.string() + ")");
  }
  std::error_code ec;
  fs::remove(log, ec);
  if (rc == ENOENT) return "gnuplot is not installed (scripts/setup.sh installs gnuplot-nox)";
  if (rc != 0) return "cannot start gnuplot: " + std::string(std::strerror(rc));
  return {};
}

}  // namespace motioncue::report
