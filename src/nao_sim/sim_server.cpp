// The simulated NAO: one poll() loop serving every client, so the backend is touched from one
// thread only and stop() is prompt (a pipe wakes the loop).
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
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <mutex>
#include <stdexcept>

#include "anv1/nao/errors.hpp"
#include "anv1/nao/proxies.hpp"
#include "anv1/nao/session.hpp"
#include "anv1/nao_sim/sim.hpp"
#include "anv1/nao/transport.hpp"

namespace anv1::nao {

using Kind = Type::Kind;

void SimServerConfig::validate() const {
  (void)parse_url(listen);
  if (max_clients < 1 || max_clients > 1024)
    throw std::invalid_argument("SimServerConfig.max_clients must be in 1..1024, got " + std::to_string(max_clients));
  if (max_message_bytes < 1024u || max_message_bytes > (1u << 30))
    throw std::invalid_argument("SimServerConfig.max_message_bytes must be in 1024..1073741824, got " +
                                std::to_string(max_message_bytes));
  if (write_timeout.count() < 1 || write_timeout.count() > 60000)
    throw std::invalid_argument("SimServerConfig.write_timeout must be in 1..60000 ms, got " +
                                std::to_string(write_timeout.count()));
  if (!(max_advance > 0.0 && max_advance <= 10.0))
    throw std::invalid_argument("SimServerConfig.max_advance must be in (0, 10] s, got " + std::to_string(max_advance));
  if (!(time_scale > 0.0 && time_scale <= 1000.0))
    throw std::invalid_argument("SimServerConfig.time_scale must be in (0, 1000], got " + std::to_string(time_scale));
  if (max_subscribers < 1 || max_subscribers > 64)
    throw std::invalid_argument("SimServerConfig.max_subscribers must be in 1..64, got " + std::to_string(max_subscribers));
}

namespace {

using Args = std::vector<Value>;
using Handler = std::function<Value(const Args&)>;

struct Method {
  MetaMethod meta;
  Type params;
  Type ret;
  Handler fn;
};

struct SimObject {
  std::string name;
  std::uint32_t service_id = 0;
  std::map<std::uint32_t, Method> methods;
  std::vector<MetaSignal> signals;
  MetaObject meta() const {
    MetaObject m;
    for (const auto& kv : methods) m.methods.push_back(kv.second.meta);
    m.signals = signals;
    return m;
  }
  void add(std::uint32_t uid, const std::string& name, const std::string& ret, const std::string& params, Handler fn) {
    Method m;
    m.meta = MetaMethod{uid, ret, name, params, ""};
    m.params = Type::parse(params);
    m.ret = Type::parse(ret);
    m.fn = std::move(fn);
    methods[uid] = std::move(m);
  }
};

// Names given as a string or a list of strings.
std::vector<std::string> names_of(const Value& v) {
  std::vector<std::string> out;
  if (v.is_bytes()) {
    out.push_back(v.to_bytes());
  } else if (v.is_sequence()) {
    for (const Value& e : v.items()) out.push_back(e.to_bytes());
  } else {
    throw std::invalid_argument("joint names must be a string or a list of strings, got " + v.type().signature());
  }
  if (out.empty()) throw std::invalid_argument("no joint names given");
  return out;
}

// Numbers given as one number or a list; one number is repeated for every joint.
std::vector<double> numbers_of(const Value& v, std::size_t n, const char* what) {
  std::vector<double> out;
  if (v.is_number()) {
    out.assign(n, v.to_double());
  } else if (v.is_sequence()) {
    for (const Value& e : v.items()) out.push_back(e.to_double());
  } else {
    throw std::invalid_argument(std::string(what) + " must be a number or a list of numbers");
  }
  if (out.size() != n)
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(out.size()) + " values for " +
                                std::to_string(n) + " joints");
  for (double x : out)
    if (!std::isfinite(x)) throw std::invalid_argument(std::string(what) + " must be finite");
  return out;
}

constexpr double kPitchMin = -0.671952, kPitchMax = 0.514872;

}  // namespace

struct SimServer::Impl {
  struct Client {
    int fd = -1;
    MessageStreamReader reader;
    bool authenticated = false;
    explicit Client(int f, std::uint32_t max) : fd(f), reader(max) {}
  };

  Impl(SimBackend& b, SimServerConfig c) : backend(b), cfg(std::move(c)) {
    cfg.validate();
    bind_listen();
    if (::pipe2(wake, O_CLOEXEC | O_NONBLOCK) != 0) throw NetworkError(std::string("pipe: ") + std::strerror(errno));
    build_objects();
  }
  ~Impl() {
    for (auto& c : clients) ::close(c.fd);
    if (listen_fd >= 0) ::close(listen_fd);
    if (wake[0] >= 0) ::close(wake[0]);
    if (wake[1] >= 0) ::close(wake[1]);
  }

  SimBackend& backend;
  SimServerConfig cfg;
  Url bound;
  int listen_fd = -1;
  int wake[2] = {-1, -1};
  std::atomic<bool> stopping{false};
  std::vector<Client> clients;
  std::map<std::uint32_t, SimObject> objects;
  mutable std::mutex stats_mutex;
  SimServerStats stats;
  // ALMotion state beyond the backend
  double yaw_stiffness = 0.0, pitch_stiffness = 0.0, yaw_command = 0.0, pitch = 0.0;
  // ALVideoDevice state
  struct Subscriber {
    int camera, resolution, color_space, fps;
  };
  std::map<std::string, Subscriber> subscribers;
  std::uint64_t subscribe_counter = 0;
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

  // ---- services ------------------------------------------------------------------------------

  ServiceInfo info_of(const SimObject& o) const {
    ServiceInfo s;
    s.name = o.name;
    s.service_id = o.service_id;
    s.machine_id = "anv1-sim-nao";
    s.process_id = static_cast<std::uint32_t>(::getpid());
    s.endpoints = {bound.to_string()};
    s.session_id = "anv1-sim-session";
    s.object_uid = std::string(20, static_cast<char>('A' + o.service_id));
    return s;
  }

  void add_base_methods(SimObject& o) {
    o.add(0, "registerEvent", "L", "(IIL)", [](const Args& a) { return Value::unsigned_integer(Kind::UInt64, a[2].to_uint()); });
    o.add(1, "unregisterEvent", "v", "(IIL)", [](const Args&) { return Value(); });
    o.add(2, "metaObject", MetaObject::signature(), "(I)", [this, id = o.service_id](const Args&) {
      return objects.at(id).meta().to_value();
    });
    o.add(7, "properties", "[s]", "()", [](const Args&) { return Value::list(Type::of(Kind::String), {}); });
    o.add(8, "registerEventWithSignature", "L", "(IILs)",
          [](const Args& a) { return Value::unsigned_integer(Kind::UInt64, a[2].to_uint()); });
  }

  void build_objects() {
    const std::string sinfo = cfg.service_info_object_uid ? ServiceInfo::signature() : ServiceInfo::signature_without_uid();
    // ServiceDirectory: libqi's uids, which libqi clients expect for the directory itself.
    SimObject sd;
    sd.name = "ServiceDirectory";
    sd.service_id = kServiceDirectory;
    add_base_methods(sd);
    sd.add(100, "service", sinfo, "(s)", [this](const Args& a) {
      const std::string& name = a[0].to_bytes();
      for (const auto& kv : objects)
        if (kv.second.name == name) return info_of(kv.second).to_value(cfg.service_info_object_uid);
      throw std::runtime_error("Cannot find service '" + name + "' in index");
    });
    sd.add(101, "services", "[" + sinfo + "]", "()", [this, sinfo](const Args&) {
      std::vector<Value> all;
      for (const auto& kv : objects) all.push_back(info_of(kv.second).to_value(cfg.service_info_object_uid));
      return Value::list(Type::parse(sinfo), std::move(all));
    });
    sd.add(108, "machineId", "s", "()", [](const Args&) { return Value("anv1-sim-nao"); });
    sd.signals = {{106, "serviceAdded", "(Is)"}, {107, "serviceRemoved", "(Is)"}};
    objects[sd.service_id] = std::move(sd);

    SimObject motion;
    motion.name = "ALMotion";
    motion.service_id = 2;
    add_base_methods(motion);
    // Ids deliberately unlike libqi's (which numbers alphabetically from 100): clients must look up.
    motion.add(180, "getAngles", "[f]", "(mb)", [this](const Args& a) {
      std::vector<float> out;
      for (const std::string& j : joints(a[0])) {
        if (j == "HeadYaw") out.push_back(static_cast<float>(a[1].to_bool() ? backend.yaw() : yaw_command));
        else out.push_back(static_cast<float>(pitch));
      }
      return Value::floats(out);
    });
    auto move = [this](const Args& a, bool relative) {
      auto js = joints(a[0]);
      auto xs = numbers_of(a[1], js.size(), relative ? "changes" : "angles");
      const double f = a[2].to_double();
      if (!(f > 0.0 && f <= 1.0)) throw std::invalid_argument("fractionMaxSpeed must be in (0, 1], got " + std::to_string(f));
      auto lim = backend.yaw_limits();
      for (std::size_t k = 0; k < js.size(); ++k) {
        if (js[k] == "HeadYaw") {
          if (yaw_stiffness <= 0.0) continue;  // a joint without stiffness does not move
          yaw_command = std::clamp(relative ? backend.yaw() + xs[k] : xs[k], lim.first, lim.second);
          backend.set_yaw_target(yaw_command, f);
        } else if (pitch_stiffness > 0.0) {
          pitch = std::clamp(relative ? pitch + xs[k] : xs[k], kPitchMin, kPitchMax);
        }
      }
      return Value();
    };
    motion.add(181, "setAngles", "v", "(mmf)", [move](const Args& a) { return move(a, false); });
    motion.add(182, "changeAngles", "v", "(mmf)", [move](const Args& a) { return move(a, true); });
    motion.add(183, "setStiffnesses", "v", "(mm)", [this](const Args& a) {
      auto js = joints(a[0]);
      auto xs = numbers_of(a[1], js.size(), "stiffnesses");
      for (std::size_t k = 0; k < js.size(); ++k) {
        const double s = std::clamp(xs[k], 0.0, 1.0);
        (js[k] == "HeadYaw" ? yaw_stiffness : pitch_stiffness) = s;
      }
      return Value();
    });
    motion.add(184, "getStiffnesses", "[f]", "(m)", [this](const Args& a) {
      std::vector<float> out;
      for (const std::string& j : joints(a[0])) out.push_back(static_cast<float>(j == "HeadYaw" ? yaw_stiffness : pitch_stiffness));
      return Value::floats(out);
    });
    motion.add(185, "getLimits", "m", "(m)", [this](const Args& a) {
      std::vector<Value> rows;
      auto lim = backend.yaw_limits();
      for (const std::string& j : joints(a[0])) {
        std::vector<float> r = j == "HeadYaw"
                                   ? std::vector<float>{static_cast<float>(lim.first), static_cast<float>(lim.second),
                                                        static_cast<float>(backend.max_yaw_velocity()), 0.547f}
                                   : std::vector<float>{static_cast<float>(kPitchMin), static_cast<float>(kPitchMax), 7.19f, 1.543f};
        std::vector<Value> dyn;
        for (float x : r) dyn.push_back(Value::dynamic(Value(x)));
        rows.push_back(Value::dynamic(Value::list(Type::of(Kind::Dynamic), std::move(dyn))));
      }
      return Value::list(Type::of(Kind::Dynamic), std::move(rows));
    });
    motion.add(186, "getBodyNames", "[s]", "(s)", [this](const Args& a) { return Value::strings(joints(a[0])); });
    objects[motion.service_id] = std::move(motion);

    SimObject video;
    video.name = "ALVideoDevice";
    video.service_id = 3;
    add_base_methods(video);
    video.add(150, "subscribeCamera", "s", "(siiii)", [this](const Args& a) {
      CameraSettings c;
      c.name = a[0].to_bytes();
      c.camera = static_cast<int>(a[1].to_int());
      c.resolution = static_cast<int>(a[2].to_int());
      c.color_space = static_cast<int>(a[3].to_int());
      c.fps = static_cast<int>(a[4].to_int());
      c.validate();
      if (static_cast<int>(subscribers.size()) >= cfg.max_subscribers)
        throw std::runtime_error("ALVideoDevice::subscribeCamera: " + std::to_string(subscribers.size()) +
                                 " subscribers already; unsubscribe some first");
      std::string handle = c.name + "_" + std::to_string(subscribe_counter++);
      subscribers[handle] = Subscriber{c.camera, c.resolution, c.color_space, c.fps};
      set_subscriber_count();
      return Value(handle);
    });
    video.add(151, "getImageRemote", "m", "(s)", [this](const Args& a) {
      auto it = subscribers.find(a[0].to_bytes());
      if (it == subscribers.end()) throw std::runtime_error("ALVideoDevice::getImageRemote: unknown subscriber '" + a[0].to_bytes() + "'");
      auto [w, h] = resolution_size(it->second.resolution);
      Image rgb = backend.render(w, h);
      int layers = 3;
      std::string px = pack_image(rgb, it->second.color_space, layers);
      auto now = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
      const float hf = static_cast<float>(60.97 * M_PI / 360.0), vf = static_cast<float>(47.64 * M_PI / 360.0);
      std::vector<Value> f{Value(w), Value(h), Value(layers), Value(it->second.color_space),
                           Value(static_cast<std::int32_t>(now / 1000000)), Value(static_cast<std::int32_t>(now % 1000000)),
                           Value::raw(std::move(px)), Value(it->second.camera), Value(hf), Value(vf), Value(-hf), Value(-vf)};
      std::vector<Value> dyn;
      for (auto& x : f) dyn.push_back(Value::dynamic(std::move(x)));
      return Value::list(Type::of(Kind::Dynamic), std::move(dyn));
    });
    video.add(152, "unsubscribe", "b", "(s)", [this](const Args& a) {
      if (subscribers.erase(a[0].to_bytes()) == 0)
        throw std::runtime_error("ALVideoDevice::unsubscribe: unknown subscriber '" + a[0].to_bytes() + "'");
      set_subscriber_count();
      return Value(true);
    });
    video.add(153, "getSubscribers", "[s]", "()", [this](const Args&) {
      std::vector<std::string> names;
      for (const auto& kv : subscribers) names.push_back(kv.first);
      return Value::strings(names);
    });
    objects[video.service_id] = std::move(video);

    SimObject sim;
    sim.name = kSimulationService;
    sim.service_id = 4;
    add_base_methods(sim);
    sim.add(100, "resetScene", "v", "(sL)", [this](const Args& a) {
      if (!backend.reset_scene(parse_start_side(a[0].to_bytes()), a[1].to_uint()))
        throw std::runtime_error("ANV1Simulation.resetScene: this backend cannot reset its scene");
      yaw_command = backend.yaw();
      return Value();
    });
    sim.add(101, "groundTruth", "m", "()", [this](const Args&) {
      auto g = backend.ground_truth();
      if (!g) throw std::runtime_error("ANV1Simulation.groundTruth: this backend has no ground truth");
      std::vector<Value> f{Value::dynamic(Value(static_cast<int>(g->cell))), Value::dynamic(Value(g->u)),
                           Value::dynamic(Value(g->v)), Value::dynamic(Value(g->bearing))};
      return Value::list(Type::of(Kind::Dynamic), std::move(f));
    });
    objects[sim.service_id] = std::move(sim);
  }

  void set_subscriber_count() {
    std::lock_guard<std::mutex> l(stats_mutex);
    stats.subscribers = static_cast<int>(subscribers.size());
  }

  static std::vector<std::string> joints(const Value& v) {
    std::vector<std::string> out;
    for (const std::string& n : names_of(v)) {
      if (n == "Head" || n == "Body" || n == "JointActuators") {
        out.push_back("HeadYaw");
        out.push_back("HeadPitch");
      } else if (n == "HeadYaw" || n == "HeadPitch") {
        out.push_back(n);
      } else {
        throw std::invalid_argument("ALMotion: '" + n + "' is not a joint or chain of this robot (HeadYaw, HeadPitch, Head)");
      }
    }
    return out;
  }

  // ---- messages ------------------------------------------------------------------------------

  Message reply_to(const Message& call, MessageType type, std::string body) {
    Message r;
    r.header = call.header;
    r.header.type = type;
    r.header.flags = 0;
    r.body = std::move(body);
    return r;
  }

  Message error_reply(const Message& call, const std::string& text) {
    {
      std::lock_guard<std::mutex> l(stats_mutex);
      ++stats.errors;
    }
    return reply_to(call, MessageType::Error, encode(Value(text), Type::of(Kind::Dynamic)));
  }

  Message authenticate(Client& c, const Message& m) {
    const Type caps_t = Type::parse("{sm}");
    Value given = decode(m.body, caps_t, {});
    bool ok = true;
    std::string why;
    if (!cfg.auth_user.empty() || !cfg.auth_token.empty()) {
      const Value* u = given.find("auth_user");
      const Value* t = given.find("auth_token");
      ok = u && t && u->is_bytes() && t->is_bytes() && u->to_bytes() == cfg.auth_user && t->to_bytes() == cfg.auth_token;
      if (!ok) why = "wrong or missing auth_user / auth_token";
    }
    std::vector<std::pair<Value, Value>> es;
    for (const char* k : {"ClientServerSocket", "MessageFlags"}) es.emplace_back(Value(k), Value::dynamic(Value(true)));
    for (const char* k : {"MetaObjectCache", "ObjectPtrUID", "RelativeEndpointURI", "RemoteCancelableCalls"})
      es.emplace_back(Value(k), Value::dynamic(Value(false)));
    es.emplace_back(Value("__qi_auth_state"), Value::dynamic(Value(static_cast<std::uint32_t>(ok ? 3 : 1))));
    if (!ok) es.emplace_back(Value("__qi_auth_err_reason"), Value::dynamic(Value(why)));
    c.authenticated = ok;
    return reply_to(m, MessageType::Reply, encode(Value::map(Type::of(Kind::String), Type::of(Kind::Dynamic), std::move(es)), caps_t));
  }

  // Returns false when nothing is to be sent back (posts, stray replies).
  bool handle(Client& c, const Message& m, Message& out) {
    if (m.header.type != MessageType::Call && m.header.type != MessageType::Post) return false;
    const bool reply = m.header.type == MessageType::Call;
    {
      std::lock_guard<std::mutex> l(stats_mutex);
      if (reply) ++stats.calls;
    }
    try {
      if (m.header.service == kServiceServer && m.header.action == kActionAuthenticate) {
        out = authenticate(c, m);
        return reply;
      }
      if (!c.authenticated) {
        out = error_reply(m, "Not authenticated: the first call must be authenticate (service 0, action 8)");
        return reply;
      }
      auto ot = objects.find(m.header.service);
      if (ot == objects.end() || m.header.object != kMainObject) {
        out = error_reply(m, "No such object: service " + std::to_string(m.header.service) + ", object " +
                                 std::to_string(m.header.object));
        return reply;
      }
      auto mt = ot->second.methods.find(m.header.action);
      if (mt == ot->second.methods.end()) {
        out = error_reply(m, ot->second.name + ": no method with id " + std::to_string(m.header.action));
        return reply;
      }
      const Method& meth = mt->second;
      Value args = (m.header.flags & kFlagDynamicPayload) ? decode(m.body, Type::of(Kind::Dynamic), {})
                                                          : decode(m.body, meth.params, {});
      const auto& items = args.items();
      if (items.size() != meth.params.children.size())
        throw std::invalid_argument(meth.meta.name + " takes " + std::to_string(meth.params.children.size()) +
                                    " arguments, got " + std::to_string(items.size()));
      Value result = meth.fn(items);
      out = reply_to(m, MessageType::Reply, meth.ret.kind == Kind::Void ? std::string() : encode(result, meth.ret));
      return reply;
    } catch (const std::exception& e) {
      out = error_reply(m, e.what());
      return reply;
    }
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
        Message m = c.reader.pop();
        Message r;
        if (handle(c, m, r) && !send_all(c.fd, encode_message(r))) return false;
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
