// The simulated NAO's ALVideoDevice: bounded subscriptions, frames rendered on request.
#include <chrono>
#include <cmath>
#include <iterator>
#include <stdexcept>

#include "anv1/core/nao_spec.hpp"
#include "services.hpp"

namespace anv1::nao::sim {

namespace {

// The top camera's edges, from nao_spec's field of view, as the image array reports them.
ImageFov top_camera_fov() {
  const float h = static_cast<float>(nao_spec::kTopCameraHorizontalFovDeg * M_PI / 360.0);
  const float v = static_cast<float>(nao_spec::kTopCameraVerticalFovDeg * M_PI / 360.0);
  return ImageFov{h, v, -h, -v};
}

void report(const VideoState& s) {
  if (s.on_count) s.on_count(static_cast<int>(s.subscribers.size()));
}

}  // namespace

void add_video_device(ServiceTable& table, SimBackend& backend, VideoState& state) {
  SimObject& video = table.add("ALVideoDevice", kVideoDeviceServiceId);
  SimBackend* b = &backend;
  VideoState* st = &state;
  video.add(150, "subscribeCamera", "s", "(siiii)", [st](const Args& a) {
    CameraSettings c;
    c.name = a[0].to_bytes();
    c.camera = static_cast<int>(a[1].to_int());
    c.resolution = static_cast<Resolution>(a[2].to_int());
    c.color_space = static_cast<ColorSpace>(a[3].to_int());
    c.fps = static_cast<int>(a[4].to_int());
    c.validate("ALVideoDevice.subscribeCamera");
    if (static_cast<int>(st->subscribers.size()) >= st->max_subscribers)
      throw std::runtime_error("ALVideoDevice::subscribeCamera: " + std::to_string(st->subscribers.size()) +
                               " subscribers already; unsubscribe some first");
    std::string handle = c.name + "_" + std::to_string(st->next_handle++);
    st->subscribers[handle] = Subscriber{c.camera, c.resolution, c.color_space, c.fps, st->caller};
    report(*st);
    return Value(handle);
  });
  video.add(151, "getImageRemote", "m", "(s)", [b, st](const Args& a) {
    auto it = st->subscribers.find(a[0].to_bytes());
    if (it == st->subscribers.end())
      throw std::runtime_error("ALVideoDevice::getImageRemote: unknown subscriber '" + a[0].to_bytes() + "'");
    const Subscriber& s = it->second;
    auto [w, h] = resolution_size(s.resolution);
    Image rgb = b->render(w, h);
    if (rgb.width != w || rgb.height != h)
      throw std::runtime_error("ALVideoDevice::getImageRemote: the backend rendered " + std::to_string(rgb.width) +
                               "x" + std::to_string(rgb.height) + " pixels, not " + std::to_string(w) + "x" +
                               std::to_string(h));
    const auto now = std::chrono::duration_cast<std::chrono::microseconds>(
                         std::chrono::system_clock::now().time_since_epoch()).count();
    return alimage_value(rgb, s.color_space, s.camera, now, top_camera_fov());
  });
  video.add(152, "unsubscribe", "b", "(s)", [st](const Args& a) {
    if (st->subscribers.erase(a[0].to_bytes()) == 0)
      throw std::runtime_error("ALVideoDevice::unsubscribe: unknown subscriber '" + a[0].to_bytes() + "'");
    report(*st);
    return Value(true);
  });
  video.add(153, "getSubscribers", "[s]", "()", [st](const Args&) {
    std::vector<std::string> names;
    for (const auto& kv : st->subscribers) names.push_back(kv.first);
    return Value::strings(names);
  });
}

void end_subscriptions_of(VideoState& state, std::uint64_t owner) {
  std::size_t before = state.subscribers.size();
  for (auto it = state.subscribers.begin(); it != state.subscribers.end();)
    it = it->second.owner == owner ? state.subscribers.erase(it) : std::next(it);
  if (state.subscribers.size() != before) report(state);
}

}  // namespace anv1::nao::sim
