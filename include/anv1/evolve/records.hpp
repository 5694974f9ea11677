#pragma once
/// \file The binary records the evolve files are built of; each written and read by one function here.
///
///   shape    u64 layer count, u32 size per layer, u8 hidden activation, u8 output activation; since
///            shape record version 2, u8 recurrent (0/1), u32 input history (the net's memory)
///   genome   u64 parameter count, f32 per parameter
///   fitness  u64 count, f64 per value

#include <cstdint>
#include <string>
#include <vector>

#include "anv1/core/binary.hpp"
#include "anv1/evolve/mlp.hpp"
#include "anv1/evolve/population.hpp"

namespace anv1 {

/// Shape record versions: 1 holds no memory (files from before recurrent nets: genome files 2, strategy
/// states 1-2), 2 appends it. write_shape writes the latest.
inline constexpr int kShapeRecordVersion = 2;

/// Writes a shape record (version kShapeRecordVersion).
inline void write_shape(BinaryWriter& w, const MlpShape& s) {
  w.u64(s.sizes.size());
  for (int n : s.sizes) w.u32(static_cast<std::uint32_t>(n));
  w.u8(static_cast<std::uint8_t>(s.hidden));
  w.u8(static_cast<std::uint8_t>(s.output));
  w.u8(s.memory.recurrent ? 1 : 0);
  w.u32(static_cast<std::uint32_t>(s.memory.history));
}

/// Reads a shape record of `record_version` (1: a feedforward net) and validates it (sizes, memory,
/// parameter cap, activation codes); fails through `r`.
inline MlpShape read_shape(BinaryReader& r, int record_version) {
  MlpShape s;
  const std::uint64_t layers = r.u64();
  if (layers < 2 || layers > 64) r.fail("implausible layer count " + std::to_string(layers));
  for (std::uint64_t i = 0; i < layers; ++i) {
    const std::uint32_t n = r.u32();
    if (n < 1 || n > 65536) r.fail("layer " + std::to_string(i) + " has " + std::to_string(n) + " units, not 1..65536");
    s.sizes.push_back(static_cast<int>(n));
  }
  const std::uint8_t h = r.u8(), o = r.u8();
  if (h > static_cast<std::uint8_t>(Activation::Linear) || o > static_cast<std::uint8_t>(Activation::Linear))
    r.fail("unknown activation code");
  s.hidden = static_cast<Activation>(h);
  s.output = static_cast<Activation>(o);
  if (record_version >= 2) {
    const std::uint8_t recurrent = r.u8();
    if (recurrent > 1) r.fail("recurrent flag " + std::to_string(recurrent) + ", not 0 or 1");
    const std::uint32_t history = r.u32();
    if (history > static_cast<std::uint32_t>(kMaxMlpHistory))
      r.fail("input history " + std::to_string(history) + ", not 0.." + std::to_string(kMaxMlpHistory));
    s.memory = {recurrent == 1, static_cast<int>(history)};
  }
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(e.what());
  }
  return s;
}

/// Writes a genome record.
inline void write_genome(BinaryWriter& w, const Genome& g) {
  w.f32s(g.data(), static_cast<std::size_t>(g.size()));
}

/// read_genome's `params` for a record whose length is not known yet (the reader checks it later).
inline constexpr Eigen::Index kAnyLength = -1;

/// Reads a genome record of exactly `params` parameters (any number for kAnyLength); fails through `r`
/// otherwise.
inline Genome read_genome(BinaryReader& r, Eigen::Index params, const std::string& which = "genome") {
  std::vector<float> p = r.f32s();
  if (params == kAnyLength) return Eigen::Map<Genome>(p.data(), static_cast<Eigen::Index>(p.size()));
  if (static_cast<Eigen::Index>(p.size()) != params)
    r.fail(which + " has " + std::to_string(p.size()) + " parameters, its shape needs " + std::to_string(params));
  return Eigen::Map<Genome>(p.data(), params);
}

}  // namespace anv1
