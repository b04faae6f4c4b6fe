// motioncue::core alone: the version and revision compiled into the library.
#include <cstdio>
#include <cstring>

#include <motioncue/version.hpp>

int main() {
  std::printf("consumer_core: motioncue %s (git %s)\n", motioncue::version(), motioncue::git_revision());
  return std::strcmp(motioncue::version(), motioncue::kVersionString) == 0 && std::strlen(motioncue::git_revision()) > 0 ? 0 : 1;
}
