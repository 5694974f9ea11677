// Uses only the header-only ANv1 core: ask/tell by hand on a 1-D target, a checkpoint-free loop.
#include <anv1/evolve.hpp>
#include <algorithm>
#include <cstdio>
#include <vector>

int main() {
  // Evolve a 1-1 linear net whose output at input 1 should be 0.5.
  anv1::Anv1Strategy s({}, anv1::MlpShape({1, 1}, anv1::Activation::Linear, anv1::Activation::Linear), 3);
  anv1::Mlp net(s.shape());
  Eigen::VectorXf x(1);
  x << 1.0f;
  double best = -1e9;
  for (int g = 0; g < 40; ++g) {
    const anv1::Population& pop = s.ask();
    std::vector<double> f;
    for (Eigen::Index i = 0; i < pop.cols(); ++i) {
      const double y = net.forward(pop.col(i), x)[0];
      f.push_back(-(y - 0.5) * (y - 0.5));
    }
    for (double v : f) best = std::max(best, v);
    s.tell(f);
  }
  std::printf("anv1::evolve alone: best squared error %.6f after %d generations\n", -best, s.generation());
  return -best < 1e-3 ? 0 : 1;
}
