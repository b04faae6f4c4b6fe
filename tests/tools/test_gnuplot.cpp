// gnuplot through posix_spawnp (tools/gnuplot.hpp): figures from several threads at once
// (the replay's parallel drives), its errors, and a PATH without gnuplot.
#include <catch2/catch.hpp>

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
  }
}

TEST_CASE("gnuplot: a failing script and a missing gnuplot are reported, not thrown", "[gnuplot]") {
  test::TempDir dir;
  const std::string bad = report::run_gnuplot(dir.path / "bad.gp", "this is not gnuplot\n");
  CHECK_THAT(bad, Catch::Contains("gnuplot failed") && Catch::Contains("bad.gp") && Catch::Contains("exit status"));
  const char* path = std::getenv("PATH");
  const std::string saved = path ? path : "";
  ::setenv("PATH", dir.path.c_str(), 1);  // a folder without gnuplot
  CHECK_FALSE(report::gnuplot_available());
  const std::string missing = report::run_gnuplot(dir.path / "x.gp", "plot x\n");
  ::setenv("PATH", saved.c_str(), 1);
  CHECK_THAT(missing, Catch::Contains("not installed"));
  CHECK(fs::exists(dir.path / "x.gp"));  // the script is kept to run by hand
}
