// systemd's Type=notify and watchdog (include/motioncue/daemon/service_notify.hpp): the
// feeding rule on its own, and the daemon's messages on a notification socket of the test's.
#include <catch2/catch.hpp>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "daemon/daemon_harness.hpp"
#include "motioncue/daemon/service_notify.hpp"

using namespace motioncue;

TEST_CASE("watchdog: fed at most every half interval, and only while the loop ticks", "[daemon][systemd]") {
  WatchdogFeeder off(0.0);
  CHECK_FALSE(off.should_ping(0.0, 1));
  CHECK_FALSE(off.should_ping(100.0, 100000));
  WatchdogFeeder w(1.0);
  CHECK(w.should_ping(0.0, 1));
  CHECK_FALSE(w.should_ping(0.2, 200));  // too soon
  CHECK(w.should_ping(0.5, 500));
  CHECK_FALSE(w.should_ping(1.0, 500));  // the loop stalled: no ping, however long
  CHECK_FALSE(w.should_ping(5.0, 500));
  CHECK(w.should_ping(5.1, 501));        // ticking again
  CHECK_FALSE(w.should_ping(5.2, 400));  // a count going back is no progress either
}

namespace {
// The NOTIFY_SOCKET of a service manager: a datagram socket of this test.
struct NotifySocket {
  int fd = -1;
  std::string path;
  NotifySocket() {
    path = (std::filesystem::temp_directory_path() / ("mc_notify_" + std::to_string(::getpid()))).string();
    ::unlink(path.c_str());
    fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path.c_str());
    REQUIRE(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
  }
  ~NotifySocket() {
    ::close(fd);
    ::unlink(path.c_str());
  }
  std::vector<std::string> drain() {
    std::vector<std::string> out;
    char b[512];
    for (;;) {
      const ssize_t n = ::recv(fd, b, sizeof b, 0);
      if (n <= 0) break;
      out.emplace_back(b, std::size_t(n));
    }
    return out;
  }
};
int count(const std::vector<std::string>& m, const std::string& s) {
  int n = 0;
  for (const auto& x : m) n += x.find(s) != std::string::npos;
  return n;
}
}  // namespace

TEST_CASE("systemd: the daemon sends READY once it ticks, its state, the watchdog and STOPPING", "[daemon][systemd]") {
  NotifySocket sock;
  ::setenv("NOTIFY_SOCKET", sock.path.c_str(), 1);
  ::setenv("WATCHDOG_USEC", "100000", 1);  // 0.1 s: a ping at least every 50 ms of progress
  ::unsetenv("WATCHDOG_PID");
  std::vector<std::string> msgs;
  {
    test::DaemonHarness h(false);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < until) {
      for (auto& m : sock.drain()) msgs.push_back(m);
      if (count(msgs, "STATUS=PARKED") > 0 && count(msgs, "WATCHDOG=1") >= 3) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }  // request_stop: the park, then the exit
  for (auto& m : sock.drain()) msgs.push_back(m);
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  std::string all;
  for (const auto& m : msgs) all += m + " | ";
  INFO(all);
  REQUIRE(!msgs.empty());
  CHECK(msgs.front().find("READY=1") != std::string::npos);  // nothing before the loop runs
  CHECK(count(msgs, "READY=1") == 1);
  CHECK(count(msgs, "STATUS=PARKED") >= 1);
  CHECK(count(msgs, "WATCHDOG=1") >= 3);
  CHECK(count(msgs, "STOPPING=1") == 1);
}

TEST_CASE("systemd: without NOTIFY_SOCKET the daemon sends nothing and runs as before", "[daemon][systemd]") {
  ::unsetenv("NOTIFY_SOCKET");
  ServiceNotifier n;
  CHECK_FALSE(n.enabled());
  CHECK(n.watchdog_interval_s() == 0.0);
}
