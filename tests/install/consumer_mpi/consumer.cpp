// Evolves XOR through the installed anv1::mpi on a single rank (no mpirun): a PartitionedTask under an
// MpiTask gives the same Evaluation as the task alone.
#include <anv1/evolve.hpp>
#include <anv1/mpi/mpi_task.hpp>
#include <cstdio>

namespace {
class Xor : public anv1::PartitionedTask {
 public:
  int record_width() const override { return 1; }
  void evaluate_subset(const anv1::Population& g, const std::vector<int>&, const anv1::EvalContext&,
                       double* r) override {
    anv1::Mlp net(anv1::MlpShape({2, 4, 1}));
    for (Eigen::Index i = 0; i < g.cols(); ++i) {
      double err = 0;
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          Eigen::Vector2f x(static_cast<float>(a), static_cast<float>(b));
          const double y = net.forward(g.col(i), x)[0];
          err += (y - (a ^ b)) * (y - (a ^ b));
        }
      r[i] = 4.0 - err;
    }
  }
  anv1::Evaluation combine(const std::vector<double>& r, int) const override { return {r, {}}; }
};
}  // namespace

int main(int argc, char** argv) {
  anv1::mpi::Session session(&argc, &argv);
  Xor local;
  anv1::mpi::MpiTask task(session, local, "xor", "");
  anv1::Anv1Strategy s({}, anv1::MlpShape({2, 4, 1}), 1);
  anv1::EvolutionConfig cfg;
  cfg.max_generations = 60;
  anv1::Evolution ev(s, task, cfg);
  ev.run();
  std::printf("anv1 mpi consumer: champion fitness %.3f of 4 on %d rank(s)\n", ev.champion_fitness(), session.size());
  return ev.champion_fitness() > 3.0 ? 0 : 1;
}
