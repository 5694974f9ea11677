// Items: files whose checksum is valid but whose content breaks a library invariant (a genome shape
// past the parameter cap, a checkpoint whose state is inconsistent) are refused by name, before
// anything is used or rewritten.
#include "anv1/core/container.hpp"
#include "anv1/env/flappy_render.hpp"
#include "anv1/imageio.hpp"
#include "anv1/evolve/genome_io.hpp"
#include "anv1/evolve/loop.hpp"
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

namespace {

// Trains a 2-generation run into `run` and reads back its checkpoint's state, for a case to break.
void train_two_generations(const fs::path& run, CheckpointState& st) {
  ASSERT_EQ(run_cli("flappy train --out '" + run.string() + "' --generations 2 --pop 4 --threads 1").code, 0);
  BinaryReader r(read_container_file(run / "checkpoint.bin", kCheckpointKind), "checkpoint");
  st = decode_checkpoint_payload(r, load_genome(run / "champion.genome").shape.num_params());
}

}  // namespace

TEST(LibraryFiles, ResumeRefusesAConvergedCheckpointWithAnEmptyHistoryAndChangesNothing) {
  // Valid checksum, no generations, yet marked converged: --resume crashed on history().back() after
  // it had rewritten generations.csv to a bare header.
  Scratch s;
  const fs::path run = s.path / "run";
  const fs::path ckpt = run / "checkpoint.bin";
  CheckpointState st;
  ASSERT_NO_FATAL_FAILURE(train_two_generations(run, st));
  st.history.clear();
  st.has_champion = false;
  st.champion = Genome();
  st.converged = true;
  st.stop_reason = "target fitness reached";
  write_container_file(ckpt, kCheckpointKind, encode_checkpoint_payload(st));
  const std::string before = tree_hash(run);
  const std::string csv = read_file(run / "generations.csv");

  const CliResult res = run_cli("flappy train --resume '" + run.string() + "' --generations 3");
  expect_one_line_error(res, 2, "checkpoint.bin");
  EXPECT_NE(res.err.find("has stopped ('target fitness reached') before any generation"), std::string::npos)
      << res.err;
  EXPECT_EQ(read_file(run / "generations.csv"), csv);
  EXPECT_EQ(tree_hash(run), before);
}

TEST(LibraryFiles, ResumeRefusesACheckpointWhoseHistoryIsOutOfOrder) {
  Scratch s;
  const fs::path run = s.path / "run";
  const fs::path ckpt = run / "checkpoint.bin";
  CheckpointState st;
  ASSERT_NO_FATAL_FAILURE(train_two_generations(run, st));
  st.history[1].generation = 0;
  write_container_file(ckpt, kCheckpointKind, encode_checkpoint_payload(st));
  const std::string before = tree_hash(run);

  const CliResult res = run_cli("flappy train --resume '" + run.string() + "' --generations 3");
  expect_one_line_error(res, 2, "history record 1 is generation 0");
  EXPECT_EQ(tree_hash(run), before);
}

TEST(LibraryFiles, WritePngAndFlappyRecorderRefuseAFrameWhoseBufferIsShort) {
  // Both wrap Image::data in a cv::Mat of width x height x channels: a short buffer was read past.
  Scratch s;
  Image im(8, 8, 3);
  im.data.resize(8 * 8 * 3 - 5);
  try {
    write_png(im, s.path / "x.png");
    ADD_FAILURE() << "write_png wrote a short image";
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find("holds 187 bytes, 8x8x3 needs 192"), std::string::npos) << e.what();
  }
  for (auto kind : {FlappyRecorder::Kind::Frames, FlappyRecorder::Kind::Video}) {
    const fs::path out = kind == FlappyRecorder::Kind::Frames ? s.path / "frames" : s.path / "v.avi";
    if (kind == FlappyRecorder::Kind::Frames) fs::create_directories(out);
    FlappyRecorder rec(out, kind);
    try {
      rec.write(im);
      ADD_FAILURE() << "FlappyRecorder took a short frame";
    } catch (const ImageError& e) {
      EXPECT_EQ(std::string(e.what()), "FlappyRecorder: frame: holds 187 bytes, 8x8x3 needs 192");
    }
    EXPECT_EQ(rec.frames(), 0);
  }
  EXPECT_FALSE(fs::exists(s.path / "x.png"));
}

}  // namespace anv1::robustness

namespace anv1::robustness {

TEST(LibraryFiles, CompareResumeRefusesACorruptedPerSeedCheckpointAsBadInput) {
  // A comparison's per-seed checkpoints are read inside its runs, not through the run folder: a
  // corrupted one is bad input there too (exit 2), as it is for `flappy train --resume`.
  Scratch s;
  const fs::path run = s.path / "cmp";
  ASSERT_EQ(run_cli("flappy compare --seeds 1 --generations 2 --pop 4 --max-frames 100 --threads 1 --out '" +
                    run.string() + "'").code,
            0);
  const fs::path ckpt = run / "anv1_seed1.checkpoint.bin";
  std::string bytes = read_file(ckpt);
  bytes[bytes.size() / 2] ^= 0x40;
  atomic_write_file(ckpt, bytes);
  const CliResult r = run_cli("flappy compare --threads 1 --resume '" + run.string() + "'");
  expect_one_line_error(r, 2, "anv1_seed1.checkpoint.bin");
  EXPECT_NE(r.err.find("checksum mismatch"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(ckpt), bytes);
}

}  // namespace anv1::robustness
