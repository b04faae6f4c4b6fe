// Catch2 main with one extra option: --random-count N, the size of the seeded random
// bulk tests (ruckig-style). Default 2000.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "support/random_count.hpp"

int main(int argc, char* argv[]) {
  Catch::Session session;
  int count = motioncue::test::random_count();
  using namespace Catch::clara;
  session.cli(session.cli() | Opt(count, "n")["--random-count"]("number of seeded random cases in bulk tests"));
  if (const int rc = session.applyCommandLine(argc, argv); rc != 0) return rc;
  motioncue::test::set_random_count(count);
  return session.run();
}
