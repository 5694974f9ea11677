// The simulated NAO's socket loop: one poll() loop serving every client, so the backend is touched
// from one thread only and stop() is prompt (a pipe wakes the loop). Nothing in the loop blocks on one
// peer: a reply goes to the client's queue, sent as the socket takes it, and the client's next request
// is answered only once that reply is out, so a peer that does not read holds at most one reply (and
// costs one rendering) and is dropped when its reply makes no progress for write_timeout. Each client
// has read deadlines too (a message must finish, a full server evicts the
// longest idle), so stalled peers cannot lock others out. A failed authentication closes the
// connection, and an address that keeps failing waits longer before each new connection is served.
// Over tcps:// each client's TLS handshake is stepped by the same loop, as its socket is ready, and
// counts as part of its first message's read_timeout: a peer that stalls in it, or fails it, costs the
// others nothing.
// What a message means is dispatch.cpp's; the services are in their own files.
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
#include <exception>
#include <map>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "anv1/core/validate.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/nao/reply.hpp"
#include "anv1/nao/tls.hpp"
#include "anv1/nao/transport.hpp"
#include "dispatch.hpp"
#include "loopback.hpp"
#include "service_table.hpp"
#include "services.hpp"

namespace anv1::nao {

namespace {

// A file descriptor closed on destruction, so that no way out of the constructor leaks one.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() { reset(); }
  Fd(Fd&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  Fd& operator=(Fd&& o) noexcept {
    if (this != &o) {
      reset();
      fd_ = o.fd_;
      o.fd_ = -1;
    }
    return *this;
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

}  // namespace

struct SimServer::Impl {
  struct Client {
    Fd fd;
    std::unique_ptr<TlsConnection> tls;  ///< tcps://: the socket's TLS state (does no I/O when freed)
    TlsWant tls_want = TlsWant::Nothing;  ///< what TLS's last step waits for, which poll() must wait for
    MessageStreamReader reader;
    std::uint64_t id = 0;                ///< owns the camera subscriptions it made
    std::string address;                 ///< the peer's numeric address (authentication backoff)
    bool authenticated = false;
    bool spoke = false;                  ///< a whole message has arrived
    bool closing = false;                ///< closed once `out` is sent (refused, or failed authentication)
    Clock::time_point last_message;      ///< connected, or the last whole message arrived
    Clock::time_point message_started;   ///< first byte of the message under way
    Clock::time_point held_until;        ///< nothing is read before this (its address failed to log in)
    std::string out;                     ///< the reply not yet sent, from out_sent on (at most one)
    std::size_t out_sent = 0;
    Clock::time_point out_progress;      ///< the last time `out` shrank, or was started
    Client(Fd f, std::uint32_t max, Clock::time_point now)
        : fd(std::move(f)), reader(max), last_message(now), message_started(now), held_until(now), out_progress(now) {}
    std::size_t pending() const { return out.size() - out_sent; }
  };

  /// An address's recent failed authentications: each new connection from it waits longer.
  struct AuthFailures {
    int count = 0;
    Clock::time_point last;
  };
  static constexpr auto kAuthMemory = std::chrono::seconds(60);  ///< failures older than this are forgotten
  static constexpr std::size_t kMaxRememberedAddresses = 4096;

  Impl(SimBackend& b, SimServerConfig c) : backend(b), cfg(std::move(c)) {
    cfg.validate();
    // The certificate and key are read before anything listens: a bad one is the caller's mistake.
    if (parse_url(cfg.listen).tls) tls = TlsContext::server(cfg.cert_file, cfg.key_file);
    credentials = sim::Credentials{cfg.auth_user, cfg.auth_token};
    int p[2];
    if (::pipe2(p, O_CLOEXEC | O_NONBLOCK) != 0) throw NetworkError(std::string("pipe: ") + std::strerror(errno));
    wake_read = Fd(p[0]);
    wake_write = Fd(p[1]);
    bind_listen();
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

  SimBackend& backend;
  SimServerConfig cfg;
  sim::Credentials credentials;
  std::shared_ptr<const TlsContext> tls;  ///< tcps://: the certificate every client is served with
  Url bound;
  bool bound_loopback = false;
  Fd listen_fd, wake_read, wake_write;
  std::atomic<bool> stopping{false};
  std::vector<Client> clients;
  std::vector<Client> refusing;  ///< past max_clients: each gets an Error for its first call, then closes
  sim::ServiceTable services;
  sim::MotionState motion;
  sim::VideoState video;
  mutable std::mutex stats_mutex;
  SimServerStats stats;
  std::exception_ptr failure;  ///< what ended start()'s loop; under stats_mutex
  Clock::time_point last_advance = Clock::now();
  std::uint64_t next_client_id = 1;
  std::map<std::string, AuthFailures> auth_failures;  ///< by address

  void bind_listen() {
    Url u = parse_url(cfg.listen);
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
    addrinfo* res = nullptr;
    int rc = ::getaddrinfo(u.host.c_str(), std::to_string(u.port).c_str(), &hints, &res);
    if (rc != 0) throw NetworkError("cannot resolve listen address '" + u.host + "': " + ::gai_strerror(rc));
    const bool remote_ok = cfg.allow_remote || (!cfg.auth_user.empty() && !cfg.auth_token.empty());
    std::string err = "no address";
    for (addrinfo* ai = res; ai; ai = ai->ai_next) {
      // validate() judged the text; this is what the name resolved to (localhost could be anything).
      if (!remote_ok && !sim::is_loopback(ai->ai_addr)) {
        err = "not a loopback address";
        continue;
      }
      Fd fd(::socket(ai->ai_family, ai->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, ai->ai_protocol));
      if (fd.get() < 0) {
        err = std::strerror(errno);
        continue;
      }
      int one = 1;
      ::setsockopt(fd.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
      if (::bind(fd.get(), ai->ai_addr, ai->ai_addrlen) != 0 || ::listen(fd.get(), 16) != 0) {
        err = std::strerror(errno);
        continue;
      }
      sockaddr_storage ss{};
      socklen_t len = sizeof ss;
      ::getsockname(fd.get(), reinterpret_cast<sockaddr*>(&ss), &len);
      char host[NI_MAXHOST], serv[NI_MAXSERV];
      ::getnameinfo(reinterpret_cast<sockaddr*>(&ss), len, host, sizeof host, serv, sizeof serv,
                    NI_NUMERICHOST | NI_NUMERICSERV);
      bound.host = host;
      bound.port = static_cast<std::uint16_t>(std::stoi(serv));
      bound.tls = u.tls;
      bound_loopback = sim::is_loopback(reinterpret_cast<sockaddr*>(&ss));
      listen_fd = std::move(fd);
      break;
    }
    ::freeaddrinfo(res);
    if (listen_fd.get() < 0) throw NetworkError("cannot listen on " + cfg.listen + ": " + err);
  }

  // ---- the loop ------------------------------------------------------------------------------

  // One step of c's I/O, through TLS where the client has it (`tls_step`), else the socket's call:
  // the bytes moved, 0 when the socket takes or holds none now, -1 when the peer is gone (or its TLS
  // stream is broken).
  template <class TlsStep, class SocketCall>
  static ssize_t step_io(Client& c, TlsStep tls_step, SocketCall socket_call) {
    if (c.tls) {
      try {
        const TlsIo io = tls_step(*c.tls);
        c.tls_want = io.want;
        return io.closed ? -1 : static_cast<ssize_t>(io.bytes);
      } catch (const NetworkError&) {
        return -1;
      }
    }
    while (true) {
      const ssize_t r = socket_call();
      if (r > 0) return r;
      if (r < 0 && errno == EINTR) continue;
      return r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK) ? 0 : -1;
    }
  }

  static ssize_t transmit(Client& c, const char* data, std::size_t n) {
    return step_io(c, [&](TlsConnection& t) { return t.write(data, n); },
                   [&] { return ::send(c.fd.get(), data, n, MSG_NOSIGNAL | MSG_DONTWAIT); });
  }

  static ssize_t receive(Client& c, char* data, std::size_t n) {
    return step_io(c, [&](TlsConnection& t) { return t.read(data, n); }, [&] { return ::recv(c.fd.get(), data, n, 0); });
  }

  // Sends what the socket takes now of c's queue; false when the peer is gone.
  bool flush(Client& c, Clock::time_point now) {
    while (c.pending() > 0) {
      const ssize_t n = transmit(c, c.out.data() + c.out_sent, c.pending());
      if (n < 0) return false;
      if (n == 0) return true;
      c.out_sent += static_cast<std::size_t>(n);
      c.out_progress = now;
    }
    if (!c.out.empty()) {
      c.out.clear();
      c.out_sent = 0;
      // Its requests were not read while it waited: the message under way starts its clock now.
      c.message_started = now;
    }
    return true;
  }

  // Queues c's reply (its queue is empty: a request is answered only once the last reply is out) and
  // sends what the socket takes; false when the peer is gone.
  bool reply(Client& c, const std::string& bytes, Clock::time_point now) {
    c.out = bytes;
    c.out_sent = 0;
    c.out_progress = now;
    return flush(c, now);
  }

  // Seconds an address that failed `failures` times waits before a new connection is served: 50 ms
  // doubling to 2 s, so that guessing from one address goes at a few tries a second, not thousands.
  static Clock::duration auth_backoff(int failures) {
    const int doublings = std::min(failures - 1, 6);
    return std::min<Clock::duration>(std::chrono::milliseconds(50) * (1 << doublings), std::chrono::seconds(2));
  }

  void remember_auth_failure(const std::string& address, Clock::time_point now) {
    if (auth_failures.size() >= kMaxRememberedAddresses && !auth_failures.count(address)) {
      auto oldest = auth_failures.begin();
      for (auto it = auth_failures.begin(); it != auth_failures.end(); ++it)
        if (it->second.last < oldest->second.last) oldest = it;
      auth_failures.erase(oldest);
    }
    AuthFailures& f = auth_failures[address];
    f.count = now - f.last > kAuthMemory ? 1 : f.count + 1;
    f.last = now;
    std::lock_guard<std::mutex> l(stats_mutex);
    ++stats.auth_failures;
  }

  // Reads what is there (only while nothing waits to be sent) and answers the whole messages read (a
  // refused client: its first call gets the refusal); returns false when the client must be dropped.
  bool serve_client(Client& c, bool readable, bool refuse) {
    auto now = Clock::now();
    if (c.tls && !c.tls->established()) {
      // The handshake first (a held address's waits for the hold to end); its time counts against
      // the first message's read_timeout (stalled()).
      if (now < c.held_until) return true;
      try {
        c.tls_want = c.tls->handshake();
      } catch (const NetworkError&) {
        return false;  // not a TLS client, or it gave up
      }
      if (c.tls_want != TlsWant::Nothing) return true;
    }
    if (!flush(c, now)) return false;
    if (c.closing) return c.pending() > 0;  // a last reply under way; nothing more is read
    if (readable && c.pending() == 0 && now >= c.held_until) {
      char buf[65536];
      for (int rounds = 0; rounds < 64; ++rounds) {  // bounded: other clients get their turn
        const ssize_t n = receive(c, buf, sizeof buf);
        if (n < 0) return false;
        if (n == 0) break;
        now = Clock::now();
        if (!c.reader.in_message()) c.message_started = now;
        try {
          c.reader.feed(std::string_view(buf, static_cast<std::size_t>(n)));
        } catch (const ProtocolError&) {
          return false;  // not a qi peer, or a message over the limit: the stream cannot be resynchronised
        }
        if (c.reader.has_message()) break;  // answer before reading on
      }
    }
    // The messages read, while their replies go out at once (a peer that reads keeps the queue empty).
    while (c.pending() == 0 && !c.closing && c.reader.has_message()) {
      c.spoke = true;
      c.last_message = c.message_started = now;  // the rest of this read begins the next message
      const Message m = c.reader.pop();
      if (refuse) {
        if (m.header.type != MessageType::Call) continue;
        c.closing = true;
        if (!reply(c, encode_message(reply_to(m, MessageType::Error, encode_error_text(refusal()))), now)) return false;
        break;
      }
      video.caller = c.id;
      const sim::Dispatched d = sim::dispatch(services, credentials, c.authenticated, m);
      if (d.call || d.error) {
        std::lock_guard<std::mutex> l(stats_mutex);
        if (d.call) ++stats.calls;
        if (d.error) ++stats.errors;
      }
      if (d.auth_failed) {
        // As libqi's server: the verdict, then the connection ends.
        remember_auth_failure(c.address, now);
        c.closing = true;
      } else if (m.header.service == kServiceServer && m.header.action == kActionAuthenticate) {
        auth_failures.erase(c.address);
      }
      if (d.answer && !reply(c, encode_message(d.reply), now)) return false;
      now = Clock::now();
    }
    return !c.closing || c.pending() > 0;
  }

  std::string refusal() const {
    return "anv1 nao sim is full: " + std::to_string(cfg.max_clients) +
           " clients are connected (its max_clients); try again when one leaves";
  }

  // A client past its deadlines: its reply made no progress for write_timeout (it does not read), or
  // a message (for a newcomer, the first one, counted from the end of its hold) took longer than
  // read_timeout. Refused clients get the same time to send the call their refusal answers.
  bool stalled(const Client& c, Clock::time_point now) const {
    if (c.pending() > 0) return now - c.out_progress > cfg.write_timeout;
    if (now < c.held_until) return false;
    if (c.reader.in_message()) return now - c.message_started > cfg.read_timeout;
    return !c.spoke && now - std::max(c.last_message, c.held_until) > cfg.read_timeout;
  }

  // A connection ends: its camera subscriptions end with it, and a TLS peer is told (close_notify).
  void forget(const Client& c) {
    sim::end_subscriptions_of(video, c.id);
    if (c.tls) c.tls->close_notify();
  }

  void drop_where(std::vector<Client>& list, const std::vector<bool>& drop, bool count) {
    // Counted before the sockets close, so that a peer that sees its end also sees it counted.
    if (count) {
      std::lock_guard<std::mutex> l(stats_mutex);
      stats.dropped += static_cast<std::uint64_t>(std::count(drop.begin(), drop.end(), true));
    }
    std::size_t kept = 0;
    for (std::size_t k = 0; k < list.size(); ++k) {
      if (drop[k]) {
        forget(list[k]);
        continue;
      }
      if (kept != k) list[kept] = std::move(list[k]);
      ++kept;
    }
    list.erase(list.begin() + static_cast<std::ptrdiff_t>(kept), list.end());
  }

  // Makes room for a newcomer on a full server: the client silent for longest goes, if it has been
  // silent for idle_timeout. False when none has.
  bool evict_idle(Clock::time_point now) {
    auto idlest = clients.end();
    for (auto it = clients.begin(); it != clients.end(); ++it)
      if (!it->reader.in_message() && (idlest == clients.end() || it->last_message < idlest->last_message)) idlest = it;
    if (idlest == clients.end() || now - idlest->last_message < cfg.idle_timeout) return false;
    {
      std::lock_guard<std::mutex> l(stats_mutex);
      ++stats.dropped;
    }
    forget(*idlest);
    clients.erase(idlest);
    return true;
  }

  // The numeric address of a connected peer ("127.0.0.1"), "" when the kernel cannot say.
  static std::string peer_address(const sockaddr_storage& ss, socklen_t len) {
    char host[NI_MAXHOST];
    if (::getnameinfo(reinterpret_cast<const sockaddr*>(&ss), len, host, sizeof host, nullptr, 0, NI_NUMERICHOST) != 0)
      return "";
    return host;
  }

  // Throws NetworkError when TLS cannot be set up for it (out of memory): the connection is not served.
  Client admitted(Fd fd, const std::string& address, Clock::time_point now) {
    Client c(std::move(fd), cfg.max_message_bytes, now);
    if (tls) c.tls = std::make_unique<TlsConnection>(tls, c.fd.get(), "", address);
    c.id = next_client_id++;
    c.address = address;
    const auto f = auth_failures.find(address);
    if (f != auth_failures.end() && now - f->second.last <= kAuthMemory) c.held_until = now + auth_backoff(f->second.count);
    return c;
  }

  void accept_clients() {
    for (int k = 0; k < 16; ++k) {
      sockaddr_storage ss{};
      socklen_t len = sizeof ss;
      Fd fd(::accept4(listen_fd.get(), reinterpret_cast<sockaddr*>(&ss), &len, SOCK_NONBLOCK | SOCK_CLOEXEC));
      if (fd.get() < 0) break;
      int one = 1;
      ::setsockopt(fd.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      const auto now = Clock::now();
      const std::string address = peer_address(ss, len);
      try {
        if (static_cast<int>(clients.size()) >= cfg.max_clients && !evict_idle(now)) {
          std::lock_guard<std::mutex> l(stats_mutex);
          ++stats.refused;
          // Kept until its first call is answered with the refusal (bounded: as many as clients; past
          // that the connection closes at once).
          if (static_cast<int>(refusing.size()) < cfg.max_clients) refusing.push_back(admitted(std::move(fd), address, now));
          continue;
        }
        clients.push_back(admitted(std::move(fd), address, now));
      } catch (const NetworkError&) {
        continue;  // closed at once: it could not be served
      }
      std::lock_guard<std::mutex> l(stats_mutex);
      ++stats.connections;
    }
  }

  // After a failure: every peer sees its connection end now instead of waiting on a dead loop.
  void close_sockets() {
    for (const Client& c : clients) forget(c);
    clients.clear();
    refusing.clear();
    listen_fd.reset();
  }

  void advance_backend() {
    auto now = Clock::now();
    double dt = std::chrono::duration<double>(now - last_advance).count();
    last_advance = now;
    if (cfg.real_time && dt > 0.0) backend.advance(std::min(dt * cfg.time_scale, cfg.max_advance));
  }

  void loop(const std::atomic<bool>* external_stop) {
    try {
      serve(external_stop);
    } catch (...) {
      close_sockets();
      throw;
    }
  }

  void serve(const std::atomic<bool>* external_stop) {
    last_advance = Clock::now();
    while (!stopping.load() && !(external_stop && external_stop->load())) {
      std::vector<pollfd> fds;
      fds.push_back({listen_fd.get(), POLLIN, 0});
      fds.push_back({wake_read.get(), POLLIN, 0});
      // A client with replies to send is polled for room to send them, never for more requests.
      // A held client (its address failed to authenticate) is not polled at all until the hold ends.
      // A TLS step that waits (the handshake, a read that must write, a write that must read) is
      // polled for what it waits for.
      const auto now_polled = Clock::now();
      const auto wanted = [now_polled](const Client& c) -> short {
        if (c.pending() == 0 && now_polled < c.held_until) return 0;
        if (c.tls_want != TlsWant::Nothing) return c.tls_want == TlsWant::Write ? POLLOUT : POLLIN;
        return c.pending() > 0 ? POLLOUT : POLLIN;
      };
      for (const Client& c : clients) fds.push_back({c.fd.get(), wanted(c), 0});
      for (const Client& c : refusing) fds.push_back({c.fd.get(), wanted(c), 0});
      int rc = ::poll(fds.data(), fds.size(), 20);
      advance_backend();
      if (rc < 0) {
        if (errno == EINTR) continue;
        throw NetworkError(std::string("poll: ") + std::strerror(errno));
      }
      if (fds[1].revents) {
        char b[64];
        while (::read(wake_read.get(), b, sizeof b) > 0) {
        }
      }
      // Clients first (their indices match fds), then the refused, then deadlines, then newcomers.
      const auto served = [&](std::vector<Client>& list, std::size_t first, bool refuse) {
        std::vector<bool> drop(list.size(), false);
        const auto now = Clock::now();
        for (std::size_t k = 0; k < list.size(); ++k) {
          const short ev = fds[first + k].revents;
          // Served on any event, when messages already read wait for a queue that has emptied, and
          // when TLS holds decrypted bytes poll() cannot see. A TLS client is read on any event: its
          // read may be the step a write waited for.
          const Client& c = list[k];
          const bool due = ev != 0 || (c.pending() == 0 && c.reader.has_message()) ||
                           (c.tls && c.tls->established() && c.tls->pending());
          const bool readable = (ev & (POLLIN | POLLHUP | POLLERR)) != 0 || c.tls;
          if (now < c.held_until && (ev & (POLLHUP | POLLERR))) drop[k] = true;
          else if (due && !serve_client(list[k], readable, refuse)) drop[k] = true;
          else if (stalled(list[k], now)) drop[k] = true;
        }
        return drop;
      };
      const std::size_t n_clients = clients.size();
      std::vector<bool> drop_clients = served(clients, 2, false);
      std::vector<bool> drop_refused = served(refusing, 2 + n_clients, true);
      drop_where(clients, drop_clients, true);
      drop_where(refusing, drop_refused, false);
      if (fds[0].revents & POLLIN) accept_clients();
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
bool SimServer::loopback_only() const { return impl_->bound_loopback; }

void SimServer::start() {
  if (thread_.joinable()) throw std::logic_error("SimServer::start: already started");
  thread_ = std::thread([this] {
    try {
      impl_->loop(nullptr);
    } catch (...) {
      // The sockets are closed (clients see it); check() tells the owner why.
      std::lock_guard<std::mutex> l(impl_->stats_mutex);
      impl_->failure = std::current_exception();
    }
  });
}

void SimServer::check() const {
  std::exception_ptr f;
  {
    std::lock_guard<std::mutex> l(impl_->stats_mutex);
    f = impl_->failure;
  }
  if (f) std::rethrow_exception(f);
}

void SimServer::run(const std::atomic<bool>& stop_flag) { impl_->loop(&stop_flag); }

void SimServer::stop() {
  impl_->stopping.store(true);
  char b = 1;
  ssize_t n = ::write(impl_->wake_write.get(), &b, 1);
  (void)n;
}

SimServerStats SimServer::stats() const {
  std::lock_guard<std::mutex> l(impl_->stats_mutex);
  return impl_->stats;
}

}  // namespace anv1::nao
