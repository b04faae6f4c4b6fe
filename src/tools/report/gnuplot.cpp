#include "motioncue/tools/gnuplot.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

namespace motioncue::report {

namespace fs = std::filesystem;

bool gnuplot_available() {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string p(path);
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t c = p.find(':', start);
    const fs::path dir = p.substr(start, c == std::string::npos ? std::string::npos : c - start);
    if (::access((dir / "gnuplot").c_str(), X_OK) == 0) return true;
    if (c == std::string::npos) break;
    start = c + 1;
  }
  return false;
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
  if (!gnuplot_available()) return "gnuplot is not installed (scripts/setup.sh installs gnuplot-nox)";
  const pid_t pid = ::fork();
  if (pid < 0) return "fork failed";
  if (pid == 0) {
    const fs::path dir = script_path.parent_path();
    if (!dir.empty() && ::chdir(dir.c_str()) != 0) ::_exit(126);
    const std::string name = script_path.filename().string();
    ::execlp("gnuplot", "gnuplot", name.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0) return "waitpid failed";
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return "gnuplot failed on " + script_path.string() + " (exit status " +
           std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
  return {};
}

}  // namespace motioncue::report
