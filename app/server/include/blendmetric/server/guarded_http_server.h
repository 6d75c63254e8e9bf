// An httplib::Server that a few slow or greedy clients cannot stall. cpp-httplib gives
// every connection one worker thread for as long as the client keeps sending, and its
// read timeout is per read: a client sending one header line every few seconds ("slow
// loris") holds a thread indefinitely, and two dozen of them hold every thread. Here
//   - each request must arrive whole (request line, headers and body) within
//     `request_seconds` of its first byte, or the connection is closed;
//   - an idle keep-alive connection is closed after `keep_alive_seconds`;
//   - one peer address may hold at most `connections_per_address` connections at once
//     (0: no limit; behind a reverse proxy every connection comes from the proxy, which
//     must then do this itself), further ones are closed at once.
// It replaces httplib's per-connection loop with its own, reading through a socket stream
// that enforces the deadline; requests are still parsed and routed by httplib.
#pragma once

#include <httplib.h>

#include <mutex>
#include <string>
#include <unordered_map>

namespace blendmetric::server {

struct ConnectionLimits {
  double request_seconds = 10;    // whole request, from its first byte
  double keep_alive_seconds = 3;  // idle wait for the next request on a connection
  double io_seconds = 10;         // one read or write making no progress
  int connections_per_address = 8;
  int requests_per_connection = 100;
};

class GuardedHttpServer : public httplib::Server {
 public:
  explicit GuardedHttpServer(const ConnectionLimits& limits);
  // Binds `host`:`port` (0: any free port) and listens with a deep backlog; returns the
  // port, or -1 when the address cannot be bound. Then listen_after_bind() serves.
  int bind(const std::string& host, int port);
  // Connections closed so far for each reason (for tests and the researcher view).
  struct Counters {
    long refused = 0;   // over connections_per_address
    long too_slow = 0;  // request not whole within request_seconds
  };
  Counters counters() const;

 private:
  bool process_and_close_socket(socket_t sock) override;
  bool admit(const std::string& address);
  void leave(const std::string& address);

  ConnectionLimits limits_;
  int listen_socket_ = -1;
  mutable std::mutex mutex_;
  std::unordered_map<std::string, int> open_;  // connections per address
  Counters counters_;
};

}  // namespace blendmetric::server
