#include <gtest/gtest.h>

#include "anv1/evolve/mlp.hpp"
#include "anv1/evolve/operators.hpp"

using namespace anv1;

TEST(MlpShape, CountsParametersOfEveryLayer) {
  MlpShape s({3, 7, 1});
  EXPECT_EQ(s.num_params(), 3 * 7 + 7 + 7 * 1 + 1);  // 36, the baseline's
  EXPECT_EQ(MlpShape({3, 50, 1}).num_params(), 251);
  EXPECT_EQ(s.weight_offset(1), 28);
  EXPECT_EQ(s.bias_offset(1), 35);
}

TEST(MlpShape, OffsetsAreSixtyFourBitBeyondIntRange) {
  // Not validated (sizes set directly): 3-65536-65536-1 has 4,295,229,441 parameters, more than an int.
  MlpShape s;
  s.sizes = {3, 65536, 65536, 1};
  EXPECT_EQ(s.weight_offset(1), Eigen::Index{65536} * 4);
  EXPECT_EQ(s.bias_offset(1), Eigen::Index{65536} * 4 + Eigen::Index{65536} * 65536);
  EXPECT_EQ(s.num_params(), Eigen::Index{65536} * 4 + Eigen::Index{65536} * 65537 + 65537);
  EXPECT_THROW(s.validate(), std::invalid_argument);  // and over the documented cap
}

TEST(MlpShape, AnOffsetPastSixtyFourBitsThrowsInsteadOfWrapping) {
  MlpShape s;
  s.sizes.assign(40, 1 << 30);  // 39 layers of 2^60 weights each: the sum leaves 64 bits
  try {
    (void)s.num_params();
    FAIL();
  } catch (const std::overflow_error& e) {
    EXPECT_NE(std::string(e.what()).find("overflows 64 bits"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)s.weight_offset(41), std::out_of_range);
}

TEST(MlpShape, RejectsTooFewLayersAndNonPositiveSizes) {
  EXPECT_THROW(MlpShape({3}), std::invalid_argument);
  try {
    MlpShape({3, 0, 1});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sizes[1]"), std::string::npos);
  }
}

TEST(Mlp, ForwardMatchesHandComputedTwoLayerNet) {
  // 2-2-1, linear hidden, sigmoid output. W0 column-major (out x in): column j = weights from input j.
  MlpShape s({2, 2, 1}, Activation::Linear, Activation::Sigmoid);
  Genome g(9);
  // W0 = [[1, 2], [3, 4]] stored column-major: 1, 3, 2, 4; b0 = [0.5, -1]; W1 = [1, -1]; b1 = 0.25
  g << 1, 3, 2, 4, 0.5f, -1, 1, -1, 0.25f;
  Mlp net(s);
  Eigen::Vector2f x(1.0f, 2.0f);
  // h = [1*1 + 2*2 + 0.5, 3*1 + 4*2 - 1] = [5.5, 10]; y = sigmoid(5.5 - 10 + 0.25) = sigmoid(-4.25)
  float y = net.forward(g, x)[0];
  EXPECT_NEAR(y, 1.0 / (1.0 + std::exp(4.25)), 1e-6);
}

TEST(Mlp, ActivationsBehaveAsNamed) {
  Eigen::VectorXf v(3);
  v << -2, 0, 3;
  Eigen::VectorXf r = v;
  apply_activation(Activation::Relu, r);
  EXPECT_EQ(r, (Eigen::VectorXf(3) << 0, 0, 3).finished());
  Eigen::VectorXf t = v;
  apply_activation(Activation::Tanh, t);
  EXPECT_NEAR(t[2], std::tanh(3.0f), 1e-6);
  EXPECT_EQ(parse_activation("linear"), Activation::Linear);
  EXPECT_THROW(parse_activation("softmax"), std::invalid_argument);
}

TEST(Mlp, BatchForwardEqualsSingleForwards) {
  MlpShape s({3, 5, 2}, Activation::Tanh, Activation::Linear);
  Rng rng(4);
  Genome g = random_genome(s, {}, rng);
  Eigen::MatrixXf xs = Eigen::MatrixXf::Random(3, 6);
  Mlp net(s);
  Eigen::MatrixXf ys = net.forward_batch(g, xs);
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(ys.col(i).isApprox(net.forward(g, xs.col(i)), 1e-6f));
}

TEST(Mlp, RejectsGenomeOfWrongLength) {
  Mlp net(MlpShape({3, 7, 1}));
  Genome g = Genome::Zero(35);
  EXPECT_THROW(net.forward(g, Eigen::Vector3f::Zero()), std::invalid_argument);
}
