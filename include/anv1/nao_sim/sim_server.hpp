#pragma once
/// \file The simulated NAO: a qi messaging server (ServiceDirectory, ALMotion, ALVideoDevice and
/// the ANV1Simulation scene service) over a SimBackend, so that any NAOqi client (this library,
/// libqi, Choregraphe scripts) drives a simulated head as it would a robot. `anv1 nao sim` serves
/// the MuJoCo head world through it; tests use a fake or the kinematic backend.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "anv1/nao_sim/sim_backend.hpp"

namespace anv1::nao {

/// Settings of the simulated NAO; validated by SimServer.
struct SimServerConfig {
  std::string listen = "tcp://127.0.0.1:9559";  ///< tcp://host:port or tcps://host:port; port 0 picks a free port
  /// tcps:// only (and then both needed): the PEM certificate (chain) the server presents and its
  /// private key. Read when the server is made, before it listens: a file that is missing, unreadable,
  /// not PEM, or a key that is not the certificate's, is a ConfigError naming the field.
  std::string cert_file;
  std::string key_file;  ///< see cert_file
  int max_clients = 16;                          ///< concurrent connections, 1 .. 1024
  std::uint32_t max_message_bytes = 1u << 20;    ///< largest request body, 1 KiB .. 1 GiB
  /// A client whose reply makes no progress for this long (it does not read) is dropped, 1 ms .. 60 s.
  /// The loop never waits on it: a client's next request is answered once its last reply is out.
  std::chrono::milliseconds write_timeout{5000};
  /// A client must finish each message within this of its first byte, and its first message within
  /// this of connecting (over tcps://, the TLS handshake included), or it is dropped: a few stalled
  /// peers cannot hold every place. 1 ms .. 10 min.
  std::chrono::milliseconds read_timeout{5000};
  /// When the server is full, a newcomer takes the place of the connection that has sent nothing
  /// for longest, if that is at least this long; otherwise it is refused with an Error saying so.
  /// 1 ms .. 1 h.
  std::chrono::milliseconds idle_timeout{30000};
  /// Serve a listen address other than loopback (127.0.0.0/8, ::1, localhost) without credentials.
  /// Off: such an address needs auth_user and auth_token, so that nobody on the network drives the
  /// head unasked.
  bool allow_remote = false;
  bool real_time = true;          ///< advance the backend by the wall-clock time between requests
  double max_advance = 0.5;       ///< s, longest single advance (a paused server does not jump), (0, 10]
  /// Simulated seconds per wall-clock second, (0, 1000]: above 1 the head moves faster than a NAO's
  /// (experiments finish sooner; NaoHead still waits for each move to settle).
  double time_scale = 1.0;
  bool service_info_object_uid = true;  ///< false: 6-field ServiceInfo, as older NAOqi
  int max_subscribers = 8;        ///< camera subscriptions alive at once, 1 .. 64 (NAOqi refuses more); a connection's end with it
  /// When set, clients must send this auth_user and auth_token. A wrong pair is answered and the
  /// connection closed; an address with recent failures waits 50 ms doubling to 2 s (the failures of the
  /// last minute) before each new connection of it is served.
  std::string auth_user;
  std::string auth_token;         ///< see auth_user
  /// Throws ConfigError naming the field (SimServerConfig.<field>) and its allowed range.
  void validate() const;
};

/// Counters, for tests and the CLI.
struct SimServerStats {
  std::uint64_t connections = 0;  ///< accepted so far
  std::uint64_t calls = 0;        ///< Call messages answered (Reply or Error)
  std::uint64_t errors = 0;       ///< Error replies made (a failed Post counts, though it is not answered)
  int subscribers = 0;            ///< camera subscriptions alive now
  std::uint64_t refused = 0;      ///< connections turned away: the server was full
  std::uint64_t dropped = 0;      ///< connections ended by the server or the peer: stalled, idle, closed
  std::uint64_t auth_failures = 0;  ///< authenticate calls with wrong or missing credentials
};

/// The simulated NAO server. Binds in the constructor (so the port is known at once); serves on a
/// background thread after start(), or in the caller's thread with run().
class SimServer {
 public:
  /// Binds `config.listen` (validated first); `backend` must outlive the server.
  SimServer(SimBackend& backend, SimServerConfig config = {});
  /// Stops and joins the thread, closes every socket.
  ~SimServer();
  SimServer(const SimServer&) = delete;
  SimServer& operator=(const SimServer&) = delete;
  /// The bound port (the picked one when the config said 0).
  std::uint16_t port() const;
  /// tcp://host:port (tcps:// for TLS) actually bound.
  std::string url() const;
  /// True when only this machine can connect (bound to a loopback address).
  bool loopback_only() const;
  /// Serves on a background thread until stop() or destruction. Should the loop fail (poll, the
  /// backend), it closes every socket, so clients see the end at once, and check() reports why.
  void start();
  /// Rethrows what ended start()'s loop, if anything did; returns while it serves or after stop().
  void check() const;
  /// Serves in this thread until `stop` becomes true (checked every 20 ms) or stop() is called;
  /// a failure of the loop closes every socket and leaves as an exception.
  void run(const std::atomic<bool>& stop);
  /// Asks the loop to end; returns at once (the destructor joins).
  void stop();
  /// A snapshot of the counters.
  SimServerStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::thread thread_;
};

}  // namespace anv1::nao
