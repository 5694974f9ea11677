#pragma once
/// \file Genome files: an MLP shape and its weights, in the anv1 container (kind "ANV1GENO").
/// Payload: shape record, genome record, f64 fitness (records.hpp).

#include <filesystem>
#include <string>

#include "anv1/core/container.hpp"
#include "anv1/evolve/records.hpp"

namespace anv1 {

/// A genome with the shape it belongs to.
struct GenomeFile {
  MlpShape shape;
  Genome genome;
  double fitness = 0.0;  ///< the fitness it scored when saved (informational)
};

/// Genome files. Version 3 holds the net's memory (shape record 2); version 2 files (feedforward nets)
/// still load; version 1 (anv1 0.1) checksummed another layout and is refused.
inline constexpr ContainerKind kGenomeFileKind{"ANV1GENO", 3, "genome file", 2};

/// Writes `g` atomically. Throws std::invalid_argument when the genome does not fit the shape.
inline void save_genome(const std::filesystem::path& path, const GenomeFile& g) {
  g.shape.validate();
  if (g.genome.size() != g.shape.num_params())
    throw std::invalid_argument("save_genome: genome has " + std::to_string(g.genome.size()) + " parameters, shape " +
                                g.shape.describe() + " needs " + std::to_string(g.shape.num_params()));
  BinaryWriter w;
  write_shape(w, g.shape);
  write_genome(w, g.genome);
  w.f64(g.fitness);
  write_container_file(path, kGenomeFileKind, w.bytes());
}

/// Reads a genome file; throws FormatError naming the file when it is not one, is truncated or corrupted.
inline GenomeFile load_genome(const std::filesystem::path& path) {
  std::uint32_t version = 0;
  BinaryReader r(read_container_file(path, kGenomeFileKind, &version), "genome file '" + path.string() + "'");
  GenomeFile g;
  g.shape = read_shape(r, version >= 3 ? 2 : 1);
  g.genome = read_genome(r, g.shape.num_params());
  g.fitness = r.f64();
  r.expect_end();
  return g;
}

}  // namespace anv1
