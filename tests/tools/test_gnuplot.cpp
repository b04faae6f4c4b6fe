// gnuplot through posix_spawnp (tools/gnuplot.hpp): figures from several threads at once
// (the replay's parallel drives), its errors, and a PATH without gnuplot.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "motioncue/tools/gnuplot.hpp"
#include "support/test_support.hpp"

using namespace motioncue;
namespace fs = std::filesystem;

TEST_CASE("gnuplot: scripts run in their folder, from four threads at once", "[gnuplot]") {
  REQUIRE(report::gnuplot_available());  // scripts/setup.sh installs gnuplot-nox
  test::TempDir dir;
  std::vector<std::string> errors(4);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) {
    fs::create_directories(dir.path / std::to_string(i));
    threads.emplace_back([&, i] {
      // A relative output name: written into the script's folder (the working directory).
      errors[std::size_t(i)] = report::run_gnuplot(dir.path / std::to_string(i) / "f.gp",
                                                   "set terminal pngcairo size 200,150\nset output 'f.png'\nplot sin(x)\n");
    });
  }
  for (auto& t : threads) t.join();
  for (int i = 0; i < 4; ++i) {
    CHECK(errors[std::size_t(i)].empty());
    CHECK(fs::file_size(dir.path / std::to_string(i) / "f.png") > 100);
    CHECK_FALSE(fs::exists(dir.path / std::to_string(i) / "f.gp.log"));
  }
}

TEST_CASE("gnuplot: its warnings on a flat series stay out of the terminal, and out of the folder", "[gnuplot]") {
  // "empty y range" for an axis a drive never moves (f_y on a straight drive) was printed
  // to the replay's terminal, once per flat panel.
  REQUIRE(report::gnuplot_available());
  test::TempDir dir;
  test::write_file(dir.path / "flat.dat", "0 0\n1 0\n2 0\n");
  // This process's standard error, which gnuplot would inherit, into a file for the call.
  const fs::path captured = dir.path / "stderr.txt";
  std::fflush(stderr);
  const int saved = ::dup(STDERR_FILENO);
  const int fd = ::open(captured.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  REQUIRE((saved >= 0 && fd >= 0));
  ::dup2(fd, STDERR_FILENO);
  ::close(fd);
  const std::string err = report::run_gnuplot(dir.path / "flat.gp",
                                              "set terminal pngcairo size 200,150\nset output 'flat.png'\nplot 'flat.dat' with lines\n");
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  INFO("on standard error: " << test::read_file(captured));
  CHECK(test::read_file(captured).empty());
  CHECK(err.empty());
  CHECK(fs::file_size(dir.path / "flat.png") > 100);
  CHECK_FALSE(fs::exists(dir.path / "flat.gp.log"));
}

TEST_CASE("gnuplot: a failing script and a missing gnuplot are reported, not thrown", "[gnuplot]") {
  test::TempDir dir;
  const std::string bad = report::run_gnuplot(dir.path / "bad.gp", "this is not gnuplot\n");
  CHECK_THAT(bad, Catch::Contains("gnuplot failed") && Catch::Contains("bad.gp") && Catch::Contains("exit status"));
  // gnuplot's own words, with the script's line, and where the rest is
  CHECK_THAT(bad, Catch::Contains("line 1") && Catch::Contains("bad.gp.log"));
  CHECK(fs::exists(dir.path / "bad.gp.log"));
  const char* path = std::getenv("PATH");
  const std::string saved = path ? path : "";
  ::setenv("PATH", dir.path.c_str(), 1);  // a folder without gnuplot
  CHECK_FALSE(report::gnuplot_available());
  const std::string missing = report::run_gnuplot(dir.path / "x.gp", "plot x\n");
  ::setenv("PATH", saved.c_str(), 1);
  CHECK_THAT(missing, Catch::Contains("not installed"));
  CHECK(fs::exists(dir.path / "x.gp"));  // the script is kept to run by hand
}
