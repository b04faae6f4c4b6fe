// motioncue: the offline tool. Sub-commands: platform (ik, fk, id, workspace), replay, omct, check.
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "motioncue/param_error.hpp"
#include "motioncue/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"motioncue: motion cueing for Stewart-platform driving simulators"};
  app.set_version_flag("--version", std::string("motioncue ") + motioncue::version() + " (git " + motioncue::git_revision() + ")",
                       "Print the version and the git revision, then exit");
  app.require_subcommand(1);
  int exit_code = 0;
  motioncue::app::add_platform_commands(app);
  motioncue::app::add_replay_command(app, exit_code);
  motioncue::app::add_omct_command(app, exit_code);
  motioncue::app::add_check_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every command-line error exits 2, like a bad file.
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  } catch (const motioncue::ConfigError& e) {
    std::fprintf(stderr, "motioncue: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "motioncue: error: %s\n", e.what());
    return 1;
  }
  return exit_code;
}
