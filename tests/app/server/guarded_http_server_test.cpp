// GuardedHttpServer on loopback with raw sockets: slow clients ("slow loris") are cut at
// the request deadline and cannot stall the server, one address cannot hold every
// connection, and ordinary clients (keep-alive included) are served as before.
#include "blendmetric/server/guarded_http_server.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

namespace blendmetric::server {
namespace {

class Serving {
 public:
  explicit Serving(const ConnectionLimits& limits, int threads) : http_(limits) {
    http_.new_task_queue = [threads] {
      return new httplib::ThreadPool(static_cast<size_t>(threads));
    };
    http_.Get("/hello", [](const httplib::Request& req, httplib::Response& res) {
      res.set_content("hello " + req.remote_addr, "text/plain");
    });
    port_ = http_.bind("127.0.0.1", 0);
    thread_ = std::thread([this] { http_.listen_after_bind(); });
    while (!http_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ~Serving() {
    http_.stop();
    thread_.join();
  }
  int port() const { return port_; }
  GuardedHttpServer::Counters counters() const { return http_.counters(); }

 private:
  GuardedHttpServer http_;
  int port_ = 0;
  std::thread thread_;
};

// A TCP connection to 127.0.0.1:port from the loopback address `source` (any 127.x.y.z
// works on Linux), so one test can be several client addresses.
int connect_from(const char* source, int port) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in from{};
  from.sin_family = AF_INET;
  inet_pton(AF_INET, source, &from.sin_addr);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<uint16_t>(port));
  inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
  if (::bind(s, reinterpret_cast<sockaddr*>(&from), sizeof from) != 0 ||
      ::connect(s, reinterpret_cast<sockaddr*>(&to), sizeof to) != 0) {
    ::close(s);
    return -1;
  }
  return s;
}

bool send_all(int s, const std::string& text) {
  return ::send(s, text.data(), text.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(text.size());
}

// Everything the server sends until it closes, or until `seconds` pass.
std::string receive_all(int s, int seconds) {
  std::string out;
  char buf[4096];
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (std::chrono::steady_clock::now() < end) {
    pollfd p{s, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    const ssize_t n = ::recv(s, buf, sizeof buf, 0);
    if (n <= 0) break;
    out.append(buf, static_cast<size_t>(n));
  }
  return out;
}

// True once the server has closed its side (EOF or reset).
bool closed_by_server(int s) {
  char c;
  const ssize_t n = ::recv(s, &c, 1, MSG_DONTWAIT);
  return n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK);
}

std::string get_hello(const char* source, int port) {
  const int s = connect_from(source, port);
  if (s < 0) return "";
  send_all(s, "GET /hello HTTP/1.1\r\nHost: t\r\nConnection: close\r\n\r\n");
  const std::string reply = receive_all(s, 10);
  ::close(s);
  return reply;
}

TEST(GuardedHttpServer, SlowClientsAreCutAndCannotStallTheServer) {
  ConnectionLimits limits;
  limits.request_seconds = 1;
  Serving server(limits, 4);
  // 24 connections from one address, each sending one header line every 200 ms: with a
  // per-read timeout alone they would hold all 4 threads for as long as they keep going.
  std::vector<int> slow;
  for (int i = 0; i < 24; ++i) {
    const int s = connect_from("127.0.0.1", server.port());
    ASSERT_GE(s, 0);
    send_all(s, "GET /hello HTTP/1.1\r\n");
    slow.push_back(s);
  }
  std::atomic<bool> stop{false};
  std::atomic<int> still_open{24};
  std::thread drip([&] {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    std::vector<bool> open(slow.size(), true);
    while (!stop && std::chrono::steady_clock::now() < end) {
      int n = 0;
      for (size_t i = 0; i < slow.size(); ++i) {
        if (open[i] && (closed_by_server(slow[i]) || !send_all(slow[i], "X-Slow: 1\r\n")))
          open[i] = false;
        n += open[i];
      }
      still_open = n;
      if (n == 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  });
  // Another client is served while they drip (its own reply would otherwise wait 30 s).
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::string reply = get_hello("127.0.0.2", server.port());
  EXPECT_EQ(reply.rfind("HTTP/1.1 200", 0), 0u) << reply;
  EXPECT_NE(reply.find("hello 127.0.0.2"), std::string::npos) << reply;
  drip.join();  // ends once the server has closed every slow connection
  stop = true;
  EXPECT_EQ(still_open.load(), 0) << "slow connections the server never cut";
  EXPECT_GT(server.counters().too_slow, 0);
  for (int s : slow) ::close(s);
}

TEST(GuardedHttpServer, OneAddressHoldsAtMostItsShareOfConnections) {
  ConnectionLimits limits;
  limits.connections_per_address = 3;
  limits.request_seconds = 5;
  Serving server(limits, 8);
  // Three idle connections (opened, nothing sent) from one address are held; a fourth
  // from it is closed at once; another address is still served.
  std::vector<int> held;
  for (int i = 0; i < 3; ++i) {
    held.push_back(connect_from("127.0.0.1", server.port()));
    send_all(held.back(), "GET /hello HTTP/1.1\r\n");  // started, never finished
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // all three admitted
  const std::string refused = get_hello("127.0.0.1", server.port());
  EXPECT_EQ(refused, "") << "a fourth connection from the same address was served";
  EXPECT_EQ(server.counters().refused, 1);
  const std::string other = get_hello("127.0.0.3", server.port());
  EXPECT_EQ(other.rfind("HTTP/1.1 200", 0), 0u) << other;
  for (int s : held) ::close(s);
}

TEST(GuardedHttpServer, OrdinaryClientsAreServedOverKeepAlive) {
  Serving server(ConnectionLimits{}, 2);
  httplib::Client c("127.0.0.1", server.port());
  c.set_keep_alive(true);
  for (int i = 0; i < 20; ++i) {
    auto r = c.Get("/hello");
    ASSERT_TRUE(r) << "request " << i;
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(r->body, "hello 127.0.0.1");
  }
  // A request split into pieces that arrive quickly is one request, not a slow client.
  const int s = connect_from("127.0.0.4", server.port());
  ASSERT_GE(s, 0);
  for (const char* piece :
       {"GET /hel", "lo HTTP/1.1\r\nHo", "st: t\r\nConnection: close\r\n", "\r\n"}) {
    send_all(s, piece);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const std::string reply = receive_all(s, 5);
  ::close(s);
  EXPECT_EQ(reply.rfind("HTTP/1.1 200", 0), 0u) << reply;
  // And a 404 for what is not there.
  auto missing = c.Get("/nothing");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
}

}  // namespace
}  // namespace blendmetric::server
