// LocNet's dataset: determinism across threads, class balance, the border rule, adversarial pairs,
// labels that match the rendered pixels, and the files written.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "anv1/env/head_dataset.hpp"
#include "anv1/imageio.hpp"
#include "anv1/core/files.hpp"

namespace {

namespace fs = std::filesystem;
using anv1::Cell;
using anv1::DatasetConfig;

fs::path fresh_dir(const std::string& name) {
  fs::path p = fs::path(ANV1_BINARY_DIR) / "test_tmp" / "head_dataset" / name;
  fs::remove_all(p);
  return p;
}

DatasetConfig small(const std::string& name, long count = 40) {
  DatasetConfig c;
  c.out = fresh_dir(name).string();
  c.count = count;
  c.size = 32;
  c.seed = 7;
  c.threads = 1;
  c.sheet_tiles = 8;
  return c;
}

std::vector<std::string> lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(DatasetConfig, InvalidFieldsAreNamed) {
  auto expect_error = [](DatasetConfig c, const std::string& message) {
    try {
      c.validate();
      FAIL() << message;
    } catch (const anv1::ConfigError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  };
  DatasetConfig c = small("unused");
  EXPECT_NO_THROW(c.validate());
  c.count = 0;
  expect_error(c, "DatasetConfig.count must be in 1..1000000, got 0");
  c = small("unused");
  c.size = 4;
  expect_error(c, "DatasetConfig.size must be in 8..1024, got 4");
  c = small("unused");
  c.margin = 0.5;
  expect_error(c, "DatasetConfig.margin must be in [0, 0.15], got 0.5");
  c = small("unused");
  c.threads = 0;
  expect_error(c, "DatasetConfig.threads must be in 1..256, got 0");
  c = small("unused");
  c.depth_max = 0.2;
  expect_error(c, "DatasetConfig.depth_max must be in [depth_min, 1.4] = [0.35, 1.4], got 0.2");
  c = small("unused");
  c.max_extent = 0.01;
  expect_error(c, "DatasetConfig.max_extent must be in [min_extent, 1] = [0.09, 1], got 0.01");
  c = small("unused");
  c.yaw_range = 2.1;
  expect_error(c, "DatasetConfig.yaw_range must be in [0, 2.0857], got 2.1");
  c = small("unused");
  c.pitch_min = -0.7;
  expect_error(c, "DatasetConfig.pitch_min must be in [-0.671952, 0.514872], got -0.7");  // NAO's pitch range
  c = small("unused");
  c.out = "";
  expect_error(c, "DatasetConfig.out must be a folder name, got \"\"");
}

TEST(Dataset, InvalidSettingsWriteNothing) {
  DatasetConfig c = small("invalid");
  c.pair_fraction = 2.0;
  EXPECT_THROW(anv1::render_dataset(c), std::invalid_argument);
  EXPECT_FALSE(fs::exists(c.out));
  c = small("badscene");
  c.mjcf_xml = "<mujoco><worldbody>";
  EXPECT_THROW(anv1::render_dataset(c), anv1::MujocoError);
  EXPECT_FALSE(fs::exists(c.out));
}

// A run killed before labels.csv, rerun with a smaller count: only the rerun's images remain (issue
// item 10), with the killed writers' temporaries gone and the user's other files kept.
TEST(Dataset, RerunOfAKilledDatasetLeavesNoStaleImages) {
  DatasetConfig c = small("killed", 6);
  anv1::render_dataset(c);
  const fs::path out(c.out);
  for (const char* f : {"labels.csv", "dataset.json", "contact_sheet.png"}) fs::remove(out / f);
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  int status = 0;
  ::waitpid(dead, &status, 0);
  const std::string tmp = ".000004.png.tmp." + std::to_string(dead), alive = ".000001.png.tmp." + std::to_string(::getppid());
  anv1::atomic_write_file(out / tmp, "partial");
  anv1::atomic_write_file(out / alive, "being written");
  anv1::atomic_write_file(out / "notes.txt", "mine");
  c.count = 3;
  anv1::render_dataset(c);
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(out)) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"000000.png", "000001.png", "000002.png", "labels.csv", "dataset.json",
                                          "contact_sheet.png", "notes.txt", alive}));
  EXPECT_EQ(lines(out / "labels.csv").size(), 4u);
}

TEST(Dataset, RefusesAFolderThatHoldsADataset) {
  DatasetConfig c = small("twice", 4);
  anv1::render_dataset(c);
  try {
    anv1::render_dataset(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("already holds a dataset"), std::string::npos) << e.what();
  }
}

TEST(Dataset, WritesImagesLabelsSheetAndSummary) {
  DatasetConfig c = small("files", 20);
  const auto sum = anv1::render_dataset(c);
  const auto rows = lines(fs::path(c.out) / "labels.csv");
  ASSERT_EQ(rows.size(), 21u);
  EXPECT_EQ(rows[0], "file,class_id,class_name,u,v,pair,object,texture,yaw,pitch,scene");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::stringstream ss(rows[i]);
    std::string file, id, name;
    std::getline(ss, file, ',');
    std::getline(ss, id, ',');
    std::getline(ss, name, ',');
    EXPECT_EQ(name, anv1::cell_name(std::stoi(id)));
    EXPECT_EQ(std::stoi(id), static_cast<int>(sum.samples[i - 1].cell));
    const anv1::Image im = anv1::read_image(fs::path(c.out) / file);
    EXPECT_EQ(im.width, 32);
    EXPECT_EQ(im.height, 32);
  }
  EXPECT_TRUE(fs::exists(fs::path(c.out) / "contact_sheet.png"));
  const std::string js = anv1::read_file(fs::path(c.out) / "dataset.json");
  EXPECT_NE(js.find("\"class_counts\""), std::string::npos);
  EXPECT_NE(js.find("\"count\": 20"), std::string::npos);
}

TEST(Dataset, OutputIsIdenticalForAnyThreadCount) {
  DatasetConfig a = small("threads1", 30), b = small("threads3", 30);
  b.threads = 3;
  anv1::render_dataset(a);
  anv1::render_dataset(b);
  EXPECT_EQ(anv1::read_file(fs::path(a.out) / "labels.csv"), anv1::read_file(fs::path(b.out) / "labels.csv"));
  for (const char* f : {"000000.png", "000013.png", "000029.png", "contact_sheet.png"})
    EXPECT_EQ(anv1::read_file(fs::path(a.out) / f), anv1::read_file(fs::path(b.out) / f)) << f;
  // Another seed gives other images.
  DatasetConfig d = small("seed8", 30);
  d.seed = 8;
  anv1::render_dataset(d);
  EXPECT_NE(anv1::read_file(fs::path(a.out) / "labels.csv"), anv1::read_file(fs::path(d.out) / "labels.csv"));
}

TEST(Dataset, ProgressCountsEveryImageOnce) {
  DatasetConfig c = small("progress", 12);
  c.threads = 2;
  std::vector<long> seen;  // progress is serialised, so no lock here
  anv1::render_dataset(c, [&](long done) { seen.push_back(done); });
  ASSERT_EQ(seen.size(), 12u);
  std::sort(seen.begin(), seen.end());
  for (std::size_t k = 0; k < seen.size(); ++k) EXPECT_EQ(seen[k], static_cast<long>(k + 1));
}

TEST(Dataset, AWorkersFailureReachesTheCaller) {
  // Settings no pose can meet: every worker's first image throws, and render_dataset re-throws it.
  DatasetConfig c = small("impossible", 8);
  c.threads = 2;
  c.min_extent = 0.99;
  c.max_extent = 1.0;
  c.max_redraws = 2;
  try {
    anv1::render_dataset(c);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no valid pose"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(fs::path(c.out) / "labels.csv"));
}

TEST(Dataset, ClassesAreBalancedToWithinOne) {
  anv1::HeadWorldConfig wc;
  wc.width = wc.height = 32;
  anv1::HeadWorld w(wc);
  anv1::Image im;
  for (long count : {100L, 95L}) {
    DatasetConfig c = small("unused", count);
    std::array<long, anv1::kNumCells> n{};
    for (long i = 0; i < count; ++i) {
      // Classes come from the seed alone; sampling the labels needs no files.
      ++n[static_cast<std::size_t>(anv1::make_dataset_sample(w, c, i, im).cell)];
    }
    const auto [lo, hi] = std::minmax_element(n.begin(), n.end());
    EXPECT_LE(*hi - *lo, 1) << "count " << count;
    EXPECT_EQ(*lo, count / 10);
  }
}

// The object's pixels in `image`: where it differs from the same view with the object hidden.
struct Blob {
  long pixels = 0;
  double u = 0, v = 0;
};

Blob blob(anv1::HeadWorld& w, const anv1::Image& with) {
  anv1::ObjectSpec o = w.object();
  anv1::ObjectSpec hidden = o;
  hidden.visible = false;
  w.place_object(hidden);
  const anv1::Image without = w.render();
  w.place_object(o);
  Blob b;
  for (int y = 0; y < with.height; ++y)
    for (int x = 0; x < with.width; ++x) {
      const auto* p = with.pixel(x, y);
      const auto* q = without.pixel(x, y);
      if (std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 24) {
        ++b.pixels;
        b.u += x + 0.5;
        b.v += y + 0.5;
      }
    }
  if (b.pixels) {
    b.u /= b.pixels * with.width;
    b.v /= b.pixels * with.height;
  }
  return b;
}

TEST(Dataset, LabelsFollowTheBorderRuleAndMatchThePixels) {
  anv1::HeadWorldConfig wc;
  wc.width = wc.height = 64;
  anv1::HeadWorld w(wc);
  DatasetConfig c = small("unused", 200);
  c.size = 64;
  anv1::Image im;
  int in_view = 0, none_with_object = 0, absent = 0;
  for (long i = 0; i < c.count; ++i) {
    const auto s = anv1::make_dataset_sample(w, c, i, im);
    const Blob b = blob(w, im);
    if (s.cell == Cell::None) {
      EXPECT_EQ(b.pixels, 0) << "image " << i << ": class none, yet the object is drawn";
      if (s.has_object) {
        ++none_with_object;
        EXPECT_TRUE(w.project_object().fully_out_of_view);
      } else {
        ++absent;
      }
      continue;
    }
    ++in_view;
    // The label is the cell of the projected centre, at least `margin` from every border.
    EXPECT_EQ(anv1::cell_at(std::min(2, static_cast<int>(s.u * 3)), std::min(2, static_cast<int>(s.v * 3))), s.cell);
    for (double x : {s.u, s.v})
      for (double border : {0.0, 1.0 / 3, 2.0 / 3, 1.0}) EXPECT_GE(std::fabs(x - border), c.margin) << "image " << i;
    // What is drawn is there: big enough to see, centred (to perspective error) where the label says.
    EXPECT_GE(b.pixels, 4) << "image " << i;
    EXPECT_NEAR(b.u, s.u, 0.06) << "image " << i << " " << b.pixels << " px at " << b.u << "," << b.v << " label "
                                << s.u << "," << s.v;
    EXPECT_NEAR(b.v, s.v, 0.06) << "image " << i;
  }
  EXPECT_EQ(in_view, 180);
  EXPECT_GT(none_with_object, 5);
  EXPECT_GT(absent, 0);
}

TEST(Dataset, AdversarialPairsShareTheLookAndDifferInCell) {
  anv1::HeadWorldConfig wc;
  wc.width = wc.height = 32;
  anv1::HeadWorld w(wc);
  anv1::Image im;
  DatasetConfig c = small("unused", 40);
  c.pair_fraction = 1.0;
  for (long k = 0; k < 20; ++k) {
    const auto a = anv1::make_dataset_sample(w, c, 2 * k, im);
    const auto b = anv1::make_dataset_sample(w, c, 2 * k + 1, im);
    EXPECT_EQ(a.pair, k);
    EXPECT_EQ(b.pair, k);
    EXPECT_NE(a.cell, b.cell);
    EXPECT_EQ(a.object.shape, b.object.shape);
    EXPECT_EQ(a.object.half_size, b.object.half_size);
    EXPECT_EQ(a.object.rgb, b.object.rgb);
    EXPECT_EQ(a.object.texture, b.object.texture);
    EXPECT_EQ(a.look.backdrop_rgb, b.look.backdrop_rgb);
    EXPECT_EQ(a.look.light_intensity, b.look.light_intensity);
  }
  c.pair_fraction = 0.0;
  int same_colour = 0;
  for (long k = 0; k < 20; ++k) {
    const auto a = anv1::make_dataset_sample(w, c, 2 * k, im);
    const auto b = anv1::make_dataset_sample(w, c, 2 * k + 1, im);
    EXPECT_EQ(a.pair, -1);
    same_colour += a.look.backdrop_rgb == b.look.backdrop_rgb;
  }
  EXPECT_EQ(same_colour, 0);
}

TEST(Dataset, SampleNeedsAWorldOfTheDatasetSize) {
  anv1::HeadWorld w;  // 64 x 64
  anv1::Image im;
  DatasetConfig c = small("unused");
  EXPECT_THROW(anv1::make_dataset_sample(w, c, 0, im), std::invalid_argument);
}

TEST(Dataset, ContactSheetHasOneTilePerImage) {
  std::vector<anv1::Image> ims(5, anv1::Image(16, 16, 3));
  const auto sheet = anv1::contact_sheet(ims, {"a", "b", "c", "d", "e"}, 3, 2);
  EXPECT_EQ(sheet.width, 4 + 3 * (32 + 4));
  EXPECT_EQ(sheet.height, 4 + 2 * (32 + 16 + 4));
  EXPECT_THROW(anv1::contact_sheet(ims, {"a"}, 3, 2), std::invalid_argument);
  EXPECT_THROW(anv1::contact_sheet(ims, {"a", "b", "c", "d", "e"}, 0, 2), anv1::ConfigError);
  EXPECT_THROW(anv1::contact_sheet(ims, {"a", "b", "c", "d", "e"}, 3, 9), anv1::ConfigError);
}

TEST(Dataset, ContactSheetRefusesAnImageWhoseBufferIsShorterThanItsSize) {
  // The tile's buffer is wrapped in a cv::Mat: a short one was read past its end.
  std::vector<anv1::Image> ims(3, anv1::Image(16, 16, 3));
  ims[1].data.resize(16 * 16 * 3 - 1);
  try {
    anv1::contact_sheet(ims, {"a", "b", "c"}, 3, 2);
    FAIL();
  } catch (const anv1::ImageError& e) {
    EXPECT_EQ(std::string(e.what()), "contact_sheet: image 1: holds 767 bytes, 16x16x3 needs 768");
  }
}

}  // namespace

// --- textured scenes

namespace {

bool in(anv1::SurfaceTexture t, std::initializer_list<anv1::SurfaceTexture> set) {
  return std::find(set.begin(), set.end(), t) != set.end();
}

}  // namespace

TEST(DatasetScene, NamesParseAndBadOnesAreRefused) {
  EXPECT_EQ(anv1::parse_dataset_scene("plain"), anv1::DatasetScene::Plain);
  EXPECT_EQ(anv1::parse_dataset_scene("textured"), anv1::DatasetScene::Textured);
  EXPECT_EQ(anv1::parse_dataset_scene("mixed"), anv1::DatasetScene::Mixed);
  EXPECT_THROW(anv1::parse_dataset_scene("fancy"), std::invalid_argument);
  EXPECT_EQ(anv1::parse_texture_split("test"), anv1::TextureSplit::Test);
  EXPECT_THROW(anv1::parse_texture_split("val"), std::invalid_argument);
  DatasetConfig c = small("unused");
  c.textured_fraction = 1.5;
  EXPECT_THROW(c.validate(), anv1::ConfigError);
}

// The flag's three choices: plain never textures, textured always does, mixed does about
// textured_fraction of the images, and a mixed dataset's plain images are the plain dataset's.
TEST(DatasetScene, PlainTexturedAndMixedChooseTheRoom) {
  using anv1::DatasetScene;
  DatasetConfig c = small("unused");
  anv1::HeadWorldConfig wc;
  wc.width = wc.height = c.size;
  anv1::HeadWorld w(wc);
  anv1::Image plain_im, mixed_im, textured_im;
  int textured_in_mix = 0, compared = 0;
  for (long i = 0; i < 40; ++i) {
    c.scene = DatasetScene::Plain;
    const auto p = anv1::make_dataset_sample(w, c, i, plain_im);
    EXPECT_FALSE(p.textured);
    EXPECT_TRUE(p.look.clutter.empty());
    c.scene = DatasetScene::Textured;
    const auto t = anv1::make_dataset_sample(w, c, i, textured_im);
    EXPECT_TRUE(t.textured);
    EXPECT_NE(textured_im.data, plain_im.data) << i;
    c.scene = DatasetScene::Mixed;
    const auto m = anv1::make_dataset_sample(w, c, i, mixed_im);
    textured_in_mix += m.textured ? 1 : 0;
    EXPECT_EQ(m.cell, p.cell);
    if (!m.textured) {
      EXPECT_EQ(mixed_im.data, plain_im.data) << i;
      ++compared;
    } else {
      EXPECT_EQ(mixed_im.data, textured_im.data) << i;
    }
    // A pair shares its room.
    if (m.pair >= 0 && i % 2 == 1) {
      EXPECT_EQ(m.textured, anv1::make_dataset_sample(w, c, i - 1, mixed_im).textured);
    }
  }
  EXPECT_GT(textured_in_mix, 8);
  EXPECT_LT(textured_in_mix, 32);
  EXPECT_GT(compared, 0);
  c.textured_fraction = 0.0;
  for (long i = 0; i < 10; ++i) EXPECT_FALSE(anv1::make_dataset_sample(w, c, i, mixed_im).textured);
}

TEST(DatasetScene, TexturedImagesAreSeeded) {
  DatasetConfig c = small("unused");
  c.scene = anv1::DatasetScene::Textured;
  anv1::HeadWorldConfig wc;
  wc.width = wc.height = c.size;
  anv1::HeadWorld w(wc), other(wc);
  anv1::Image a, b;
  for (long i : {0L, 5L, 17L}) {
    anv1::make_dataset_sample(w, c, i, a);
    anv1::make_dataset_sample(other, c, i, b);
    EXPECT_EQ(a.data, b.data) << i;
  }
  c.seed = 8;
  anv1::make_dataset_sample(w, c, 17, b);
  EXPECT_NE(a.data, b.data);
}

// The held-out split: training never draws the test patterns or clutter shapes, the test split draws
// nothing else (posters, flat boxes on a wall, are in both); clutter is desaturated and far.
TEST(DatasetScene, TheTestSplitHoldsOnlyHeldOutPatternsAndClutter) {
  using anv1::ClutterShape;
  using anv1::SurfaceTexture;
  DatasetConfig c = small("unused");
  c.scene = anv1::DatasetScene::Textured;
  anv1::HeadWorldConfig wc;
  wc.width = wc.height = c.size;
  anv1::HeadWorld w(wc);
  anv1::Image im;
  int faulted = 0, clutter = 0;
  for (auto split : {anv1::TextureSplit::Train, anv1::TextureSplit::Test}) {
    c.split = split;
    const bool test = split == anv1::TextureSplit::Test;
    for (long i = 0; i < 60; ++i) {
      const auto s = anv1::make_dataset_sample(w, c, i, im);
      for (SurfaceTexture t : {s.look.backdrop_texture, s.look.table_texture, s.look.floor_texture}) {
        if (t == SurfaceTexture::None) continue;
        EXPECT_EQ(in(t, {SurfaceTexture::Cross, SurfaceTexture::Blobs}), test) << anv1::surface_texture_name(t);
      }
      for (const auto& k : s.look.clutter) {
        ++clutter;
        const double mx = std::max({k.rgb[0], k.rgb[1], k.rgb[2]}), mn = std::min({k.rgb[0], k.rgb[1], k.rgb[2]});
        EXPECT_LE((mx - mn) / mx, 0.35 + 1e-9);
        EXPECT_GE(std::hypot(k.position[0], k.position[1]), 1.38 - 1e-9);
        if (k.half_size[0] < 0.01) continue;  // a poster
        const bool held_out = k.shape == ClutterShape::Capsule || k.shape == ClutterShape::Ellipsoid;
        EXPECT_EQ(held_out, test);
      }
      const auto& f = s.faults;
      faulted += (f.exposure != 1.0 || f.gamma != 1.0 || f.blur_length > 1 || f.noise_sigma > 0 || f.jpeg_quality > 0);
    }
  }
  EXPECT_GT(clutter, 60);
  EXPECT_GT(faulted, 90);
}
