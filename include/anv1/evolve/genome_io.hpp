#pragma once
/// \file Genome files: an MLP shape and its weights, checksummed.
/// Layout (little-endian): "ANV1GENO", u32 version, shape, f32 params, f64 fitness, u64 FNV-1a of all before.

#include <filesystem>
#include <string>

#include "anv1/evolve/io.hpp"
#include "anv1/evolve/mlp.hpp"
#include "anv1/evolve/population.hpp"

namespace anv1 {

/// A genome with the shape it belongs to.
struct GenomeFile {
  MlpShape shape;
  Genome genome;
  double fitness = 0.0;  ///< the fitness it scored when saved (informational)
};

namespace detail {
inline constexpr char kGenomeMagic[] = "ANV1GENO";
inline constexpr std::uint32_t kGenomeVersion = 1;
}  // namespace detail

/// Writes `g` atomically. Throws std::invalid_argument when the genome does not fit the shape.
inline void save_genome(const std::filesystem::path& path, const GenomeFile& g) {
  g.shape.validate();
  if (g.genome.size() != g.shape.num_params())
    throw std::invalid_argument("save_genome: genome has " + std::to_string(g.genome.size()) + " parameters, shape " +
                                g.shape.describe() + " needs " + std::to_string(g.shape.num_params()));
  BinaryWriter w;
  for (int i = 0; i < 8; ++i) w.u8(static_cast<std::uint8_t>(detail::kGenomeMagic[i]));
  w.u32(detail::kGenomeVersion);
  w.u64(g.shape.sizes.size());
  for (int s : g.shape.sizes) w.u32(static_cast<std::uint32_t>(s));
  w.u8(static_cast<std::uint8_t>(g.shape.hidden));
  w.u8(static_cast<std::uint8_t>(g.shape.output));
  w.f32s(g.genome.data(), static_cast<std::size_t>(g.genome.size()));
  w.f64(g.fitness);
  std::string bytes = w.bytes();
  BinaryWriter sum;
  sum.u64(fnv1a64(bytes.data(), bytes.size()));
  atomic_write_file(path, bytes + sum.bytes());
}

/// Reads a genome file; throws FormatError naming the file when it is not one, is truncated or corrupted.
inline GenomeFile load_genome(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);
  const std::string what = "genome file '" + path.string() + "'";
  if (bytes.size() < 8 + 4 + 8 || bytes.compare(0, 8, detail::kGenomeMagic, 8) != 0)
    throw FormatError(what + ": not an anv1 genome file");
  BinaryReader tail(bytes.substr(bytes.size() - 8), what);
  if (tail.u64() != fnv1a64(bytes.data(), bytes.size() - 8)) throw FormatError(what + ": checksum mismatch (corrupted)");
  const std::string body = bytes.substr(0, bytes.size() - 8);
  BinaryReader r(body, what);
  for (int i = 0; i < 8; ++i) r.u8();
  if (std::uint32_t v = r.u32(); v != detail::kGenomeVersion) r.fail("unsupported version " + std::to_string(v));
  GenomeFile g;
  std::uint64_t layers = r.u64();
  if (layers < 2 || layers > 64) r.fail("implausible layer count " + std::to_string(layers));
  for (std::uint64_t i = 0; i < layers; ++i) g.shape.sizes.push_back(static_cast<int>(r.u32()));
  std::uint8_t h = r.u8(), o = r.u8();
  if (h > 3 || o > 3) r.fail("unknown activation code");
  g.shape.hidden = static_cast<Activation>(h);
  g.shape.output = static_cast<Activation>(o);
  try {
    g.shape.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(e.what());
  }
  std::vector<float> p = r.f32s();
  if (static_cast<int>(p.size()) != g.shape.num_params())
    r.fail("holds " + std::to_string(p.size()) + " parameters, its shape " + g.shape.describe() + " needs " +
           std::to_string(g.shape.num_params()));
  g.genome = Eigen::Map<Genome>(p.data(), static_cast<Eigen::Index>(p.size()));
  g.fitness = r.f64();
  r.expect_end();
  return g;
}

}  // namespace anv1
