#include <gtest/gtest.h>

#include <filesystem>

#include "anv1/evolve/genome_io.hpp"
#include "anv1/evolve/operators.hpp"
#include "anv1/evolve/rng.hpp"
#include "support/temp_dir.hpp"

using namespace anv1;
namespace fs = std::filesystem;

TEST(GenomeFile, RoundTripsShapeWeightsAndFitness) {
  anv1::test::TempDir scratch;
  const fs::path p = scratch.path / "g.genome";
  Rng rng(1);
  GenomeFile g{MlpShape({3, 50, 1}, Activation::Tanh, Activation::Sigmoid), {}, 1234.5};
  g.genome = random_genome(g.shape, {}, rng);
  save_genome(p, g);
  GenomeFile back = load_genome(p);
  EXPECT_EQ(back.shape, g.shape);
  EXPECT_EQ(back.genome, g.genome);
  EXPECT_EQ(back.fitness, 1234.5);
}

TEST(GenomeFile, RejectsTruncatedCorruptedAndForeignFiles) {
  anv1::test::TempDir scratch;
  const fs::path p = scratch.path / "g.genome";
  Rng rng(1);
  GenomeFile g{MlpShape({3, 7, 1}), {}, 0};
  g.genome = random_genome(g.shape, {}, rng);
  save_genome(p, g);
  std::string bytes = read_file(p);
  atomic_write_file(p, bytes.substr(0, 30));
  EXPECT_THROW(load_genome(p), FormatError);
  std::string flipped = bytes;
  flipped[50] ^= 1;
  atomic_write_file(p, flipped);
  EXPECT_THROW(load_genome(p), FormatError);
  atomic_write_file(p, "PNG....... not a genome at all");
  EXPECT_THROW(load_genome(p), FormatError);
  EXPECT_THROW(load_genome(p.string() + ".missing"), std::runtime_error);
  GenomeFile wrong{MlpShape({3, 7, 1}), Genome::Zero(35), 0};
  EXPECT_THROW(save_genome(p, wrong), std::invalid_argument);
}

TEST(BinaryReader, HugeLengthFieldFailsWithoutAllocating) {
  BinaryWriter w;
  w.u64(~0ULL);  // a count of 2^64-1 floats
  BinaryReader r(w.bytes(), "blob");
  EXPECT_THROW(r.f32s(), FormatError);
}

TEST(Rng, IsDeterministicAndDerivedSeedsDiffer) {
  Rng a(5), b(5);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next(), b.next());
  EXPECT_NE(derive_seed(1, {0, 1}), derive_seed(1, {1, 0}));
  EXPECT_NE(derive_seed(1, {0}), derive_seed(2, {0}));
  EXPECT_EQ(derive_seed(1, {3, 4}), derive_seed(1, {3, 4}));
  // Golden value from an independent Python transcription of SplitMix64 seeding + xoshiro256**.
  Rng g(42);
  EXPECT_EQ(g.next(), 0x15780b2e0c2ec716ULL);
}

TEST(Rng, BoundedDrawsAreUniform) {
  Rng r(3);
  std::vector<int> c(6, 0);
  for (int i = 0; i < 60000; ++i) ++c[static_cast<std::size_t>(r.below(6))];
  for (int x : c) EXPECT_NEAR(x / 60000.0, 1.0 / 6, 0.01);
  double s = 0, ss = 0;
  for (int i = 0; i < 50000; ++i) {
    double z = r.normal();
    s += z;
    ss += z * z;
  }
  EXPECT_NEAR(s / 50000, 0.0, 0.02);
  EXPECT_NEAR(ss / 50000, 1.0, 0.03);
}
