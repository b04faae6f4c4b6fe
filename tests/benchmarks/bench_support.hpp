#pragma once
// Benchmarks report medians and spread. MC_BENCH(name, body) runs `body` as a Catch2
// BENCHMARK (its mean and standard deviation) and again through median_ns(): 201 samples
// of a batch sized to ~20 µs, printing the median and the 10th/90th percentiles per call.
// Shared, noisy machines: the median is the figure to quote.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <catch2/catch.hpp>

namespace motioncue::bench {

struct Spread {
  double median_ns, p10_ns, p90_ns, p99_ns;
};

template <class T>
inline void sink(T v) {
  asm volatile("" : : "r,m"(v) : "memory");  // keep the result alive
}

template <class F>
Spread median_ns(const char* name, F&& f, int samples = 201) {
  using clock = std::chrono::steady_clock;
  // Size the batch so that one sample lasts about 20 µs.
  int batch = 1;
  for (;;) {
    const auto a = clock::now();
    for (int i = 0; i < batch; ++i) sink(f());
    const double ns = std::chrono::duration<double, std::nano>(clock::now() - a).count();
    if (ns > 20000.0 || batch > (1 << 20)) break;
    batch *= 2;
  }
  std::vector<double> t(static_cast<std::size_t>(samples));
  for (auto& s : t) {
    const auto a = clock::now();
    for (int i = 0; i < batch; ++i) sink(f());
    s = std::chrono::duration<double, std::nano>(clock::now() - a).count() / batch;
  }
  std::sort(t.begin(), t.end());
  const Spread sp{t[t.size() / 2], t[t.size() / 10], t[t.size() * 9 / 10], t[t.size() * 99 / 100]};
  // On a line of its own: Catch2's table leaves its last line open.
  std::printf("\nMEDIAN %-48s %10.1f ns   (p10 %.1f, p90 %.1f, p99 %.1f; %d samples x %d calls)\n", name,
              sp.median_ns, sp.p10_ns, sp.p90_ns, sp.p99_ns, samples, batch);
  std::fflush(stdout);
  return sp;
}

}  // namespace motioncue::bench

#define MC_BENCH(name, ...)                              \
  do {                                                   \
    BENCHMARK(name) { return __VA_ARGS__(); };           \
    ::motioncue::bench::median_ns(name, __VA_ARGS__);    \
  } while (0)
