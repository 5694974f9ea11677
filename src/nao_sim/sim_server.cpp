// The simulated NAO's socket loop: one poll() loop serving every client, so the backend is touched
// from one thread only and stop() is prompt (a pipe wakes the loop). What a message means is
// dispatch.cpp's; the services are in their own files.
#include "anv1/nao_sim/sim_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "anv1/core/validate.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/nao/transport.hpp"
#include "dispatch.hpp"
#include "service_table.hpp"
#include "services.hpp"

namespace anv1::nao {

void SimServerConfig::validate() const {
  try {
    (void)parse_url(listen);
  } catch (const std::invalid_argument&) {
    fail_setting("SimServerConfig.listen", "a URL tcp://host:port", "'" + listen + "'");
  }
  require_in("SimServerConfig.max_clients", max_clients, 1, 1024);
  require_in("SimServerConfig.max_message_bytes", max_message_bytes, std::uint32_t{1024}, std::uint32_t{1} << 30);
  require_ms_in("SimServerConfig.write_timeout", write_timeout, 1, 60000);
  require_in_left_open("SimServerConfig.max_advance", max_advance, 0.0, 10.0);
  require_in_left_open("SimServerConfig.time_scale", time_scale, 0.0, 1000.0);
  require_in("SimServerConfig.max_subscribers", max_subscribers, 1, 64);
}

struct SimServer::Impl {
  struct Client {
    int fd = -1;
    MessageStreamReader reader;
    bool authenticated = false;
    explicit Client(int f, std::uint32_t max) : fd(f), reader(max) {}
  };

  Impl(SimBackend& b, SimServerConfig c) : backend(b), cfg(std::move(c)) {
    cfg.validate();
    credentials = sim::Credentials{cfg.auth_user, cfg.auth_token};
    bind_listen();
    if (::pipe2(wake, O_CLOEXEC | O_NONBLOCK) != 0) throw NetworkError(std::string("pipe: ") + std::strerror(errno));
    sim::add_service_directory(services, bound.to_string(), cfg.service_info_object_uid);
    sim::add_motion(services, backend, motion);
    video.max_subscribers = cfg.max_subscribers;
    video.on_count = [this](int n) {
      std::lock_guard<std::mutex> l(stats_mutex);
      stats.subscribers = n;
    };
    sim::add_video_device(services, backend, video);
    sim::add_simulation(services, backend, motion);
  }
  ~Impl() {
    for (auto& c : clients) ::close(c.fd);
    if (listen_fd >= 0) ::close(listen_fd);
    if (wake[0] >= 0) ::close(wake[0]);
    if (wake[1] >= 0) ::close(wake[1]);
  }

  SimBackend& backend;
  SimServerConfig cfg;
  sim::Credentials credentials;
  Url bound;
  int listen_fd = -1;
  int wake[2] = {-1, -1};
  std::atomic<bool> stopping{false};
  std::vector<Client> clients;
  sim::ServiceTable services;
  sim::MotionState motion;
  sim::VideoState video;
  mutable std::mutex stats_mutex;
  SimServerStats stats;
  Clock::time_point last_advance = Clock::now();

  void bind_listen() {
    Url u = parse_url(cfg.listen);
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
    addrinfo* res = nullptr;
    int rc = ::getaddrinfo(u.host.c_str(), std::to_string(u.port).c_str(), &hints, &res);
    if (rc != 0) throw NetworkError("cannot resolve listen address '" + u.host + "': " + ::gai_strerror(rc));
    std::string err = "no address";
    for (addrinfo* ai = res; ai; ai = ai->ai_next) {
      int fd = ::socket(ai->ai_family, ai->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, ai->ai_protocol);
      if (fd < 0) continue;
      int one = 1;
      ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
      if (::bind(fd, ai->ai_addr, ai->ai_addrlen) != 0 || ::listen(fd, 16) != 0) {
        err = std::strerror(errno);
        ::close(fd);
        continue;
      }
      sockaddr_storage ss{};
      socklen_t len = sizeof ss;
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&ss), &len);
      char host[NI_MAXHOST], serv[NI_MAXSERV];
      ::getnameinfo(reinterpret_cast<sockaddr*>(&ss), len, host, sizeof host, serv, sizeof serv,
                    NI_NUMERICHOST | NI_NUMERICSERV);
      bound.host = host;
      bound.port = static_cast<std::uint16_t>(std::stoi(serv));
      listen_fd = fd;
      break;
    }
    ::freeaddrinfo(res);
    if (listen_fd < 0) throw NetworkError("cannot listen on " + cfg.listen + ": " + err);
  }

  // ---- the loop ------------------------------------------------------------------------------

  bool send_all(int fd, const std::string& bytes) {
    const auto deadline = Clock::now() + cfg.write_timeout;
    std::size_t done = 0;
    while (done < bytes.size()) {
      ssize_t n = ::send(fd, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
        if (left <= 0) return false;
        pollfd p{fd, POLLOUT, 0};
        ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 50)));
        continue;
      }
      return false;
    }
    return true;
  }

  // Reads what is there; returns false when the client must be dropped.
  bool serve_client(Client& c) {
    char buf[65536];
    for (int rounds = 0; rounds < 64; ++rounds) {  // bounded: other clients get their turn
      ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
      if (n == 0) return false;
      if (n < 0) {
        if (errno == EINTR) continue;
        return errno == EAGAIN || errno == EWOULDBLOCK;
      }
      try {
        c.reader.feed(std::string_view(buf, static_cast<std::size_t>(n)));
      } catch (const ProtocolError&) {
        return false;  // not a qi peer, or a message over the limit: the stream cannot be resynchronised
      }
      while (c.reader.has_message()) {
        const sim::Dispatched d = sim::dispatch(services, credentials, c.authenticated, c.reader.pop());
        if (d.call || d.error) {
          std::lock_guard<std::mutex> l(stats_mutex);
          if (d.call) ++stats.calls;
          if (d.error) ++stats.errors;
        }
        if (d.answer && !send_all(c.fd, encode_message(d.reply))) return false;
      }
    }
    return true;
  }

  void advance_backend() {
    auto now = Clock::now();
    double dt = std::chrono::duration<double>(now - last_advance).count();
    last_advance = now;
    if (cfg.real_time && dt > 0.0) backend.advance(std::min(dt * cfg.time_scale, cfg.max_advance));
  }

  void loop(const std::atomic<bool>* external_stop) {
    last_advance = Clock::now();
    while (!stopping.load() && !(external_stop && external_stop->load())) {
      std::vector<pollfd> fds;
      fds.push_back({listen_fd, POLLIN, 0});
      fds.push_back({wake[0], POLLIN, 0});
      for (const Client& c : clients) fds.push_back({c.fd, POLLIN, 0});
      int rc = ::poll(fds.data(), fds.size(), 20);
      advance_backend();
      if (rc < 0) {
        if (errno == EINTR) continue;
        throw NetworkError(std::string("poll: ") + std::strerror(errno));
      }
      if (fds[1].revents) {
        char b[64];
        while (::read(wake[0], b, sizeof b) > 0) {
        }
      }
      // Clients first (their indices match fds), then new connections.
      std::vector<std::size_t> drop;
      for (std::size_t k = 0; k < clients.size(); ++k) {
        if (fds[k + 2].revents == 0) continue;
        if (!serve_client(clients[k])) drop.push_back(k);
      }
      for (auto it = drop.rbegin(); it != drop.rend(); ++it) {
        ::close(clients[*it].fd);
        clients.erase(clients.begin() + static_cast<std::ptrdiff_t>(*it));
      }
      if (fds[0].revents & POLLIN) {
        for (int k = 0; k < 16; ++k) {
          int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
          if (fd < 0) break;
          if (static_cast<int>(clients.size()) >= cfg.max_clients) {
            ::close(fd);
            continue;
          }
          int one = 1;
          ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
          clients.emplace_back(fd, cfg.max_message_bytes);
          std::lock_guard<std::mutex> l(stats_mutex);
          ++stats.connections;
        }
      }
    }
  }
};

SimServer::SimServer(SimBackend& backend, SimServerConfig config)
    : impl_(std::make_unique<Impl>(backend, std::move(config))) {}

SimServer::~SimServer() {
  stop();
  if (thread_.joinable()) thread_.join();
}

std::uint16_t SimServer::port() const { return impl_->bound.port; }
std::string SimServer::url() const { return impl_->bound.to_string(); }

void SimServer::start() {
  if (thread_.joinable()) throw std::logic_error("SimServer::start: already started");
  thread_ = std::thread([this] {
    try {
      impl_->loop(nullptr);
    } catch (const std::exception&) {
      // poll() itself failed: nothing to serve with; clients see their connection close.
    }
  });
}

void SimServer::run(const std::atomic<bool>& stop_flag) { impl_->loop(&stop_flag); }

void SimServer::stop() {
  impl_->stopping.store(true);
  char b = 1;
  ssize_t n = ::write(impl_->wake[1], &b, 1);
  (void)n;
}

SimServerStats SimServer::stats() const {
  std::lock_guard<std::mutex> l(impl_->stats_mutex);
  return impl_->stats;
}

}  // namespace anv1::nao
