#include "worker_locnet.hpp"

#include "anv1/locnet/locnet.hpp"
#include "models.hpp"

namespace anv1::cli {

Classifier WorkerLocNet::classifier() const {
  if (!base) return {};
  auto net = std::make_shared<locnet::LocNet>(base->clone());
  return [net](const Image& frame) { return net->classify(frame).probs; };
}

WorkerLocNet load_worker_locnet(Perception perception, const std::string& model_flag) {
  WorkerLocNet w;
  if (perception != Perception::LocNet) return w;
  w.card = model_card_or_default(model_flag).string();
  locnet::LocNetConfig lc;
  lc.card = w.card;
  lc.threads = 1;  // parallelism comes from the workers, one LocNet each
  w.base = std::make_shared<locnet::LocNet>(lc);
  return w;
}

}  // namespace anv1::cli
