// motioncue::tools: a function compiled into the tools library.
#include <cstdio>

#include <motioncue/tools/gnuplot.hpp>

int main() {
  const std::string q = motioncue::report::gp_quote("a \"b\"");
  std::printf("consumer_tools: %s\n", q.c_str());
  return q == "\"a \\\"b\\\"\"" ? 0 : 1;
}
