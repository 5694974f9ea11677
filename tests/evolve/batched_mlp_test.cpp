// BatchedMlp (batched_mlp.hpp): every lane bit for bit RecurrentMlp's, on both paths, for shapes that
// take each branch of Eigen's order; lanes dropped mid-episode keep their pasts; bad arguments.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "anv1/core/rng.hpp"
#include "anv1/evolve/batched_mlp.hpp"
#include "anv1/evolve/lane_kernels.hpp"

using namespace anv1;

namespace {

// Values over six decades and both signs, so that any change of summation order shows in the bits.
float spread(Rng& rng) { return static_cast<float>(rng.uniform(-1.0, 1.0) * std::pow(10.0, rng.uniform(-3.0, 1.5))); }

struct Case {
  MlpShape shape;
  int lanes;
};

std::string name(const Case& c) { return c.shape.describe() + ", " + std::to_string(c.lanes) + " lanes"; }

// Steps `steps` times, comparing every lane's outputs with RecurrentMlp's; drops every third lane
// after step `drop_at` (never, if negative). Returns the number of differing outputs.
int mismatches(const Case& c, BatchedMlp::Path path, int steps, int drop_at, std::uint64_t seed) {
  Rng rng(seed);
  const MlpShape& s = c.shape;
  std::vector<Genome> genomes(static_cast<std::size_t>(c.lanes), Genome(s.num_params()));
  std::vector<const float*> ptrs;
  for (Genome& g : genomes) {
    for (Eigen::Index p = 0; p < g.size(); ++p) g[p] = spread(rng);
    ptrs.push_back(g.data());
  }
  BatchedMlp batch(s, ptrs, path);
  RecurrentMlp ref(s, c.lanes);
  std::vector<int> lane_of;  // batch lane -> reference lane
  for (int k = 0; k < c.lanes; ++k) lane_of.push_back(k);
  Eigen::VectorXf x(s.inputs()), y(s.outputs());  // y aligned: the contract's output
  int bad = 0;
  for (int t = 0; t < steps; ++t) {
    std::vector<Eigen::VectorXf> inputs;
    for (std::size_t k = 0; k < lane_of.size(); ++k) {
      for (int j = 0; j < s.inputs(); ++j) x[j] = spread(rng);
      // Now and then a signed zero, an infinity or a NaN: their signs and payloads must match too.
      if (rng.uniform() < 0.05) x[static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(s.inputs())))] =
          std::array<float, 5>{0.0f, -0.0f, INFINITY, -INFINITY, NAN}[rng.below(5)];
      for (int j = 0; j < s.inputs(); ++j) batch.input_row(j)[k] = x[j];
      inputs.push_back(x);
    }
    batch.step();
    for (std::size_t k = 0; k < lane_of.size(); ++k) {
      const int r = lane_of[k];
      ref.step_unchecked(r, genomes[static_cast<std::size_t>(r)].data(), inputs[k].data(), y.data());
      for (int j = 0; j < s.outputs(); ++j) bad += std::memcmp(&y[j], &batch.output_row(j)[k], 4) != 0;
    }
    if (t == drop_at) {
      std::vector<int> keep, kept_refs;
      for (std::size_t k = 0; k < lane_of.size(); ++k)
        if (k % 3 != 1) keep.push_back(static_cast<int>(k)), kept_refs.push_back(lane_of[k]);
      batch.keep_lanes(keep);
      lane_of = kept_refs;
      EXPECT_EQ(batch.lanes(), static_cast<int>(keep.size()));
    }
  }
  return bad;
}

std::vector<Case> cases() {
  const Activation S = Activation::Sigmoid, T = Activation::Tanh, R = Activation::Relu, L = Activation::Linear;
  return {
      {MlpShape({3, 50, 1}), 50},                                   // the paper's Flappy policy
      {MlpShape({3, 50, 1}), 133},                                  // three tiles, the last one short
      {MlpShape({3, 7, 1}, T, S), 9},                               // 4 packet units, 3 scalar ones
      {MlpShape({3, 3, 1}, S, S), 1},                               // no packet unit at all
      {MlpShape({1, 1}, S, L), 5},                                  // a dot product of one term
      {MlpShape({13, 10, 3}, T, L), 17},                            // the head's policy
      {MlpShape({5, 12, 9, 4}, R, S), 8},                           // two hidden layers, 4 outputs
      {MlpShape({130, 6, 2}, S, T), 3},                             // 130 inputs: blocks of 16 columns
      {MlpShape({2, 130, 1}, T, S), 4},                             // a 130-unit dot product
      {MlpShape({130, 8000, 1}, L, S), 1},                          // 8000 rows: blocks of 4 columns
      {MlpShape({4, 5, 5}, L, R), 11},                              // 5 outputs: one packet, one scalar
      {MlpShape({3, 50, 1}, S, S, MlpMemory{true, 0}), 21},         // Elman
      {MlpShape({3, 6, 2}, T, L, MlpMemory{false, 2}), 10},         // an input window
      {MlpShape({2, 9, 4, 1}, T, S, MlpMemory{true, 3}), 70},       // both, past one tile
  };
}

}  // namespace

TEST(BatchedMlp, EveryLaneIsRecurrentMlpsBitForBitOnTheInterleavedPath) {
  std::uint64_t seed = 1;
  for (const Case& c : cases()) EXPECT_EQ(mismatches(c, BatchedMlp::Path::Best, 6, -1, seed++), 0) << name(c);
}

TEST(BatchedMlp, EveryLaneIsRecurrentMlpsBitForBitOnThePerLanePath) {
  std::uint64_t seed = 100;
  for (const Case& c : cases()) EXPECT_EQ(mismatches(c, BatchedMlp::Path::PerLane, 4, -1, seed++), 0) << name(c);
}

TEST(BatchedMlp, LanesKeptMidEpisodeGoOnFromTheirOwnPasts) {
  std::uint64_t seed = 200;
  for (const Case& c : cases()) {
    if (c.lanes < 3) continue;
    EXPECT_EQ(mismatches(c, BatchedMlp::Path::Best, 6, 2, seed), 0) << name(c);
    EXPECT_EQ(mismatches(c, BatchedMlp::Path::PerLane, 6, 2, seed++), 0) << name(c);
  }
}

TEST(BatchedMlp, ThisBuildRunsInterleavedOnTheKernelsTheEnvironmentAllows) {
  // ctest also runs this file with ANV1_LANE_KERNELS=baseline: the baseline kernels end to end.
  const char* choice = std::getenv("ANV1_LANE_KERNELS");
  if (choice && std::string(choice) == "baseline") {
    EXPECT_FALSE(detail::avx2_available());
  }
  Genome g = Genome::Zero(MlpShape({3, 50, 1}).num_params());
  BatchedMlp net(MlpShape({3, 50, 1}), {g.data()});
  EXPECT_FALSE(BatchedMlp(MlpShape({3, 50, 1}), {g.data()}, BatchedMlp::Path::PerLane).interleaved());
#if defined(__x86_64__) && !defined(__AVX__) && !defined(__FMA__)
  // Baseline x86-64 is where Eigen's order is repeated; a silent fall back would lose the speed.
  EXPECT_TRUE(net.interleaved());
#endif
}

TEST(BatchedMlp, RefusesNoGenomesANullOneAndBadLaneLists) {
  const MlpShape s({3, 4, 1});
  Genome g = Genome::Zero(s.num_params());
  EXPECT_THROW(BatchedMlp(s, {}), std::invalid_argument);
  try {
    BatchedMlp(s, {g.data(), nullptr});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "BatchedMlp: genome 1 is null");
  }
  for (BatchedMlp::Path path : {BatchedMlp::Path::Best, BatchedMlp::Path::PerLane}) {
    BatchedMlp net(s, {g.data(), g.data(), g.data()}, path);
    EXPECT_THROW(net.keep_lanes({}), std::invalid_argument);
    EXPECT_THROW(net.keep_lanes({0, 3}), std::invalid_argument);
    try {
      net.keep_lanes({2, 1});
      FAIL();
    } catch (const std::invalid_argument& e) {
      EXPECT_STREQ(e.what(), "BatchedMlp::keep_lanes: lanes must be strictly increasing in 0..2, got 1 at position 1");
    }
    EXPECT_EQ(net.lanes(), 3);  // nothing changed
    EXPECT_THROW(net.input_row(3), std::out_of_range);
    EXPECT_THROW(net.output_row(-1), std::out_of_range);
  }
}

TEST(BatchedMlp, ARefusedLaneListLeavesTheNextStepsAsTheyWere) {
  const MlpShape s({2, 6, 1}, Activation::Tanh, Activation::Sigmoid, MlpMemory{true, 1});
  Rng rng(7);
  std::vector<Genome> genomes(3, Genome(s.num_params()));
  for (Genome& g : genomes)
    for (Eigen::Index p = 0; p < g.size(); ++p) g[p] = spread(rng);
  const std::vector<const float*> ptrs = {genomes[0].data(), genomes[1].data(), genomes[2].data()};
  for (BatchedMlp::Path path : {BatchedMlp::Path::Best, BatchedMlp::Path::PerLane}) {
    BatchedMlp refused(s, ptrs, path), plain(s, ptrs, path);
    for (int t = 0; t < 4; ++t) {
      if (t == 2) {
        EXPECT_THROW(refused.keep_lanes({1, 1}), std::invalid_argument);
      }
      for (BatchedMlp* net : {&refused, &plain})
        for (int j = 0; j < 2; ++j)
          for (int k = 0; k < 3; ++k) net->input_row(j)[k] = 0.1f * static_cast<float>(t + j - k);
      refused.step();
      plain.step();
      EXPECT_EQ(std::memcmp(refused.output_row(0), plain.output_row(0), 3 * sizeof(float)), 0) << "step " << t;
    }
  }
}

TEST(RecurrentMlp, KeepLanesKeepsThosePastsInTheirNewOrder) {
  const MlpShape s({1, 2, 1}, Activation::Tanh, Activation::Linear, MlpMemory{false, 1});
  RecurrentMlp net(s, 3);
  Genome g = Genome::Ones(s.num_params());
  float y = 0;
  for (int k = 0; k < 3; ++k) {
    const float x = static_cast<float>(k + 1);
    net.step_unchecked(k, g.data(), &x, &y);
  }
  net.keep_lanes({2, 0});
  ASSERT_EQ(net.lanes(), 2);
  EXPECT_EQ(net.state()(0, 0), 3.0f);
  EXPECT_EQ(net.state()(0, 1), 1.0f);
  EXPECT_THROW(net.keep_lanes({2}), std::out_of_range);
  EXPECT_THROW(net.keep_lanes({}), std::invalid_argument);
}
