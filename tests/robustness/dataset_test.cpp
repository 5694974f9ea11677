// `anv1 dataset` over the documented image sizes and its scene flags: every size in 8..1024 renders
// whole datasets of every scene (a blur drawn from the size used to break the fault's bound at 512
// px, 18 images in), a flag the chosen scene ignores is refused instead of dropped, and photo scenes
// refuse a folder of photographs they cannot use before writing anything.
#include <fstream>

#include "anv1/imageio.hpp"
#include "cli_case.hpp"

namespace anv1::robustness {

namespace {

int pngs_in(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ".png" && e.path().stem() != "contact_sheet";
  return n;
}

}  // namespace

TEST(DatasetCli, LargeTexturedImagesRenderWhole) {
  Scratch s;
  // 40 textured images at 512 px: the faults of about 14 of them blur, up to 31 px.
  const fs::path dir = s.path / "big";
  const CliResult r = run_cli("dataset --count 40 --image-size 512 --scene textured --sheet 0 --threads 2 --quiet --out '" +
                              dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(pngs_in(dir), 40);
}

TEST(DatasetCli, TheSmallestAndLargestSizesRenderEveryScene) {
  Scratch s;
  for (const char* size : {"8", "1024"})
    for (const char* scene : {"plain", "textured", "mixed"}) {
      const fs::path dir = s.path / (std::string(scene) + size);
      const CliResult r = run_cli(std::string("dataset --count 3 --image-size ") + size + " --scene " + scene +
                                  " --sheet 0 --threads 2 --quiet --out '" + dir.string() + "'");
      ASSERT_EQ(r.code, 0) << size << " " << scene << ": " << r.err;
      EXPECT_EQ(pngs_in(dir), 3) << size << " " << scene;
    }
}

TEST(DatasetCli, AFlagTheSceneIgnoresIsRefused) {
  Scratch s;
  const fs::path dir = s.path / "none";
  const std::string out = " --count 2 --out '" + dir.string() + "'";
  expect_one_line_error(run_cli("dataset --scene plain --textured 0.7" + out), 2,
                        "--textured sets the share of textured images of --scene mixed; --scene plain has no share to set");
  expect_one_line_error(run_cli("dataset --scene textured --textured 0.7" + out), 2, "--scene textured has no share");
  expect_one_line_error(run_cli("dataset --scene plain --split test" + out), 2,
                        "--split picks the textures of textured rooms; --scene plain has none");
  EXPECT_FALSE(fs::exists(dir));
  // Where they apply, they are taken.
  const CliResult r = run_cli("dataset --scene mixed --textured 0.7 --split test --sheet 0 --threads 1 --quiet" + out);
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(DatasetCli, PhotoScenesRefuseFoldersTheyCannotUseAndWriteNothing) {
  Scratch s;
  const fs::path dir = s.path / "out", photos = s.path / "photos";
  fs::create_directories(photos);
  const std::string out = " --count 4 --sheet 0 --quiet --out '" + dir.string() + "'";
  const std::string images = " --images '" + photos.string() + "'";
  expect_one_line_error(run_cli("dataset --scene photo" + out), 2,
                        "--images FOLDER is required: --scene photo draws photo scenes");
  expect_one_line_error(run_cli("dataset --scene mixed --photo 0.3" + out), 2, "--scene mixed with --photo above 0");
  expect_one_line_error(run_cli("dataset --scene textured --photo 0.3" + images + out), 2,
                        "--photo sets the share of photo scenes of --scene mixed");
  expect_one_line_error(run_cli("dataset --scene plain" + images + out), 2,
                        "--images gives the photographs of photo scenes; --scene plain draws none");
  expect_one_line_error(run_cli("dataset --scene photo --images '" + (s.path / "missing").string() + "'" + out), 2,
                        "is not a folder");
  expect_one_line_error(run_cli("dataset --scene photo" + images + out), 2, "holds no .png, .jpg or .jpeg file");
  std::ofstream(photos / "cut.jpg") << "\xff\xd8\xff";
  expect_one_line_error(run_cli("dataset --scene photo" + images + out), 2, "cut.jpg");
  expect_one_line_error(run_cli("dataset --scene mixed --textured 0.7 --photo 0.5" + images + out), 2,
                        "--photo");
  EXPECT_FALSE(fs::exists(dir));
  // A folder it can use: the photo rooms are rendered and labelled.
  fs::remove(photos / "cut.jpg");
  Image wall(64, 48, 3);
  for (std::size_t i = 0; i < wall.data.size(); ++i) wall.data[i] = static_cast<std::uint8_t>(i * 7 % 251);
  write_png(wall, photos / "wall.png");
  const CliResult r = run_cli("dataset --scene photo --threads 2" + images + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(pngs_in(dir), 4);
  EXPECT_NE(read_file(dir / "labels.csv").find(",photo\n"), std::string::npos);
}

}  // namespace anv1::robustness
