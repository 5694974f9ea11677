#include <gtest/gtest.h>

#include <filesystem>

#include "anv1/evolve/genome_io.hpp"
#include "anv1/evolve/operators.hpp"
#include "anv1/core/rng.hpp"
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
  EXPECT_THROW(load_genome(p.string() + ".missing"), FormatError);
  GenomeFile wrong{MlpShape({3, 7, 1}), Genome::Zero(35), 0};
  EXPECT_THROW(save_genome(p, wrong), std::invalid_argument);
}

TEST(GenomeFile, AFileOfTheFirstFormatVersionIsNamedAsSuch) {
  // anv1 0.1 wrote "ANV1GENO", u32 1, then its own layout: the version is read before anything else.
  anv1::test::TempDir scratch;
  BinaryWriter w;
  for (char c : std::string("ANV1GENO")) w.u8(static_cast<std::uint8_t>(c));
  w.u32(1);
  w.u64(2);
  w.u32(3);
  atomic_write_file(scratch.path / "old.genome", w.bytes() + std::string(40, '\0'));
  try {
    load_genome(scratch.path / "old.genome");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("format version 1, this build of anv1 reads version 2 to 3"), std::string::npos)
        << e.what();
  }
}

TEST(GenomeFile, AShapeAboveTheParameterCapIsRefusedBeforeAnythingIsAllocated) {
  // 3-65536-65536-1 has 4.3e9 parameters: the old int offsets overflowed on it.
  anv1::test::TempDir scratch;
  BinaryWriter w;
  w.u64(4);
  for (std::uint32_t n : {3u, 65536u, 65536u, 1u}) w.u32(n);
  w.u8(0);
  w.u8(0);
  w.u8(0);   // no memory
  w.u32(0);
  w.u64(0);
  w.f64(0);
  write_container_file(scratch.path / "huge.genome", kGenomeFileKind, w.bytes());
  try {
    load_genome(scratch.path / "huge.genome");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("MlpShape must be at most 268435456 parameters"), std::string::npos)
        << e.what();
  }
}
