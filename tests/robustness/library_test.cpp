// Items: files whose checksum is valid but whose content breaks a library invariant (a genome shape
// past the parameter cap, a checkpoint whose state is inconsistent) are refused by name, before
// anything is used or rewritten.
#include "anv1/core/container.hpp"
#include "anv1/evolve/genome_io.hpp"
#include "cli_case.hpp"

namespace anv1::robustness {

TEST(LibraryFiles, PlayRefusesAGenomeWhoseShapeOverflowsIntOffsets) {
  // 3-65536-65536-1: 65536 * 65537 overflowed the old int offsets and the forward pass read past
  // the buffer. The checksum is valid, so only the shape check can stop it.
  Scratch s;
  BinaryWriter w;
  w.u64(4);
  for (std::uint32_t n : {3u, 65536u, 65536u, 1u}) w.u32(n);
  w.u8(0);
  w.u8(0);
  w.u64(0);  // no parameters: the shape must be refused before the count is compared
  w.f64(0);
  const fs::path file = s.path / "huge.genome";
  write_container_file(file, kGenomeFileKind, w.bytes());
  const std::string before = tree_hash(s.path);
  const CliResult r = run_cli("flappy play --genome '" + file.string() + "'");
  expect_one_line_error(r, 2, "huge.genome");
  EXPECT_NE(r.err.find("at most 268435456 parameters"), std::string::npos) << r.err;
  EXPECT_EQ(tree_hash(s.path), before);
}

}  // namespace anv1::robustness
