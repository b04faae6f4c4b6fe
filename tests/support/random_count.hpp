#pragma once
// The size of the seeded random bulk tests (--random-count N of the Catch2 main; default
// 2000). Its own header so that the Catch2 runner includes nothing else of ours.

namespace motioncue::test {

int random_count();
void set_random_count(int n);

}  // namespace motioncue::test
