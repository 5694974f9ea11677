// Evolves a 2-4-1 net towards XOR with the installed library and prints the result.
#include <anv1/evolve.hpp>
#include <anv1/plot.hpp>
#include <anv1/version.hpp>
#include <cstdio>

namespace {
class Xor : public anv1::Task {
 public:
  anv1::Evaluation evaluate(const anv1::Population& pop, const anv1::EvalContext&) override {
    anv1::Mlp net(anv1::MlpShape({2, 4, 1}));
    anv1::Evaluation e;
    for (Eigen::Index i = 0; i < pop.cols(); ++i) {
      double err = 0;
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          Eigen::Vector2f x(static_cast<float>(a), static_cast<float>(b));
          double y = net.forward(pop.col(i), x)[0];
          err += (y - (a ^ b)) * (y - (a ^ b));
        }
      e.fitness.push_back(4.0 - err);
    }
    return e;
  }
};
}  // namespace

int main() {
  anv1::Anv1Strategy s({}, anv1::MlpShape({2, 4, 1}), 1);
  Xor task;
  anv1::EvolutionConfig cfg;
  cfg.max_generations = 60;
  anv1::Evolution ev(s, task, cfg);
  ev.run();
  std::printf("anv1 %s consumer: champion fitness %.3f of 4\n", ANV1_VERSION_STRING, ev.champion_fitness());
  return ev.champion_fitness() > 3.0 ? 0 : 1;
}
