#include "blendmetric/server/guarded_http_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

namespace blendmetric::server {
namespace {

using Clock = std::chrono::steady_clock;

std::string address_of(const sockaddr_storage& a, int* port) {
  char text[INET6_ADDRSTRLEN] = "";
  *port = 0;
  if (a.ss_family == AF_INET) {
    const auto* v4 = reinterpret_cast<const sockaddr_in*>(&a);
    inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text);
    *port = ntohs(v4->sin_port);
  } else if (a.ss_family == AF_INET6) {
    const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&a);
    inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text);
    *port = ntohs(v6->sin6_port);
  }
  return text;
}

std::string peer_of(int sock, int* port) {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  if (getpeername(sock, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    *port = 0;
    return "";
  }
  return address_of(a, port);
}

// Waits for `events` on `sock` up to `ms` milliseconds; true when ready.
bool wait_for(int sock, short events, long ms) {
  if (ms <= 0) return false;
  pollfd p{sock, events, 0};
  const auto end = Clock::now() + std::chrono::milliseconds(ms);
  while (true) {
    const long left =
        std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count();
    const int r = ::poll(&p, 1, static_cast<int>(std::max(0L, left)));
    if (r > 0) return true;
    if (r == 0 || errno != EINTR) return false;
  }
}

long to_ms(double seconds) { return static_cast<long>(seconds * 1000.0); }

// A socket stream whose reads share one deadline per request; buffered, because
// httplib reads request lines a byte at a time.
class DeadlineStream final : public httplib::Stream {
 public:
  DeadlineStream(int sock, long io_ms) : sock_(sock), io_ms_(io_ms) {}

  void start_request(long budget_ms) {
    deadline_ = Clock::now() + std::chrono::milliseconds(budget_ms);
  }
  bool deadline_passed() const { return late_; }

  bool is_readable() const override { return begin_ < end_ || wait_for(sock_, POLLIN, read_ms()); }
  bool is_writable() const override { return wait_for(sock_, POLLOUT, io_ms_); }

  ssize_t read(char* ptr, size_t size) override {
    if (begin_ == end_) {
      const long budget = read_ms();
      if (!wait_for(sock_, POLLIN, budget)) {
        late_ = late_ || budget < io_ms_;  // the request's deadline, not a stalled read
        return -1;
      }
      if (size >= sizeof buffer_) return receive(ptr, size);  // large reads skip the buffer
      const ssize_t n = receive(buffer_, sizeof buffer_);
      if (n <= 0) return n;
      begin_ = 0;
      end_ = static_cast<size_t>(n);
    }
    const size_t n = std::min(size, end_ - begin_);
    std::memcpy(ptr, buffer_ + begin_, n);
    begin_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    // Past its deadline the connection is finished: httplib would otherwise answer the
    // half-read request with a 400 and read the slow client's next line as a new request.
    if (late_ || !wait_for(sock_, POLLOUT, io_ms_)) return -1;
    ssize_t n;
    do n = ::send(sock_, ptr, size, MSG_NOSIGNAL);
    while (n < 0 && errno == EINTR);
    return n;
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = peer_of(sock_, &port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    if (getsockname(sock_, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
      ip.clear();
      port = 0;
      return;
    }
    ip = address_of(a, &port);
  }
  socket_t socket() const override { return sock_; }

 private:
  // What is left of the request's deadline, and at most one read's worth.
  long read_ms() const {
    const long left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline_ - Clock::now()).count();
    return std::min(left, io_ms_);
  }
  ssize_t receive(char* ptr, size_t size) {
    ssize_t n;
    do n = ::recv(sock_, ptr, size, 0);
    while (n < 0 && errno == EINTR);
    return n;
  }

  int sock_;
  long io_ms_;
  Clock::time_point deadline_ = Clock::now();
  bool late_ = false;
  char buffer_[4096];
  size_t begin_ = 0, end_ = 0;
};

}  // namespace

GuardedHttpServer::GuardedHttpServer(const ConnectionLimits& limits) : limits_(limits) {
  set_socket_options([this](socket_t sock) {
    const int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    listen_socket_ = sock;
  });
}

int GuardedHttpServer::bind(const std::string& host, int port) {
  if (port == 0) {
    port = bind_to_any_port(host);
  } else if (!bind_to_port(host, port)) {
    port = -1;
  }
  // Debian's cpp-httplib listens with a backlog of 5: with a few hundred participants
  // connecting at once the kernel drops SYNs and clients wait a 1 s retransmit.
  if (port >= 0 && listen_socket_ >= 0) ::listen(listen_socket_, 1024);
  return port;
}

GuardedHttpServer::Counters GuardedHttpServer::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

bool GuardedHttpServer::admit(const std::string& address) {
  std::lock_guard lock(mutex_);
  int& n = open_[address];
  if (limits_.connections_per_address > 0 && n >= limits_.connections_per_address) {
    ++counters_.refused;  // n > 0 here, so the entry is the open connections' own
    return false;
  }
  ++n;
  return true;
}

void GuardedHttpServer::leave(const std::string& address) {
  std::lock_guard lock(mutex_);
  auto it = open_.find(address);
  if (it != open_.end() && --it->second <= 0) open_.erase(it);
}

bool GuardedHttpServer::process_and_close_socket(socket_t sock) {
  int port = 0;
  const std::string address = peer_of(sock, &port);
  bool ret = false;
  if (admit(address)) {
    DeadlineStream stream(sock, to_ms(limits_.io_seconds));
    for (int left = std::max(1, limits_.requests_per_connection);
         left > 0 && svr_sock_ != INVALID_SOCKET; --left) {
      if (!wait_for(sock, POLLIN, to_ms(limits_.keep_alive_seconds))) break;
      stream.start_request(to_ms(limits_.request_seconds));
      bool closed = false;
      ret = process_request(stream, left == 1, closed, nullptr);
      if (!ret || closed || stream.deadline_passed()) break;
    }
    if (stream.deadline_passed()) {
      std::lock_guard lock(mutex_);
      ++counters_.too_slow;
    }
    leave(address);
  }
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  return ret;
}

}  // namespace blendmetric::server
