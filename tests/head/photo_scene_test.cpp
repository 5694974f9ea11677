// Photo scenes: the photograph library (what it loads, what it refuses), the textures cut from it
// (the clutter rule's saturation bound, the object's grey), the renderer's photo slots (a photo shows,
// the same pixels render the same whatever the upload history, the plain room comes back) and the
// dataset's photo rooms (mixed datasets without photos unchanged, thread counts alike, labels).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "anv1/core/files.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/env/head_dataset.hpp"
#include "anv1/env/head_world.hpp"
#include "anv1/env/photo_library.hpp"
#include "anv1/imageio.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using anv1::Image;
using anv1::PhotoLibrary;
using anv1::PhotoUse;
using anv1::Rng;
using anv1::SceneLook;

// A w x h photo of saturated colour bands and a brightness ramp: it has hue and detail to lose.
Image banded(int w, int h, int shift = 0) {
  Image im(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = im.pixel(x, y);
      const int band = ((x + shift) / 7) % 3;
      p[0] = band == 0 ? 230 : 20;
      p[1] = band == 1 ? 220 : 30;
      p[2] = band == 2 ? 210 : static_cast<std::uint8_t>(y * 200 / h);
    }
  return im;
}

double max_saturation(const Image& im) {
  double s = 0;
  for (std::size_t i = 0; i < im.data.size(); i += 3) {
    const int mx = std::max({im.data[i], im.data[i + 1], im.data[i + 2]});
    const int mn = std::min({im.data[i], im.data[i + 1], im.data[i + 2]});
    if (mx > 0) s = std::max(s, static_cast<double>(mx - mn) / mx);
  }
  return s;
}

struct Photos {
  anv1::test::TempDir dir{"anv1-photos"};
  Photos() {
    anv1::write_png(banded(96, 64), dir.path / "b.png");
    fs::create_directories(dir.path / "sub");
    anv1::write_png(banded(40, 900, 3), dir.path / "sub" / "a_tall.PNG");
    anv1::write_png(banded(64, 64, 5), dir.path / "c.png");
    std::ofstream(dir.path / "notes.txt") << "not a photo";
  }
};

TEST(PhotoLibrary, LoadsEveryImageUnderTheFolderInPathOrderAndBoundsTheirSize) {
  Photos p;
  const auto lib = PhotoLibrary::load(p.dir.path);
  ASSERT_EQ(lib->size(), 3u);  // notes.txt is not an image
  EXPECT_EQ(lib->name(0), "b.png");
  EXPECT_EQ(lib->name(1), "c.png");
  EXPECT_EQ(lib->name(2), "sub/a_tall.PNG");
  EXPECT_EQ(lib->photo(0).width, 96);
  // 40 x 900 is kept at 512 on its longer side.
  EXPECT_EQ(lib->photo(2).height, anv1::kMaxLibraryPhotoSide);
  EXPECT_EQ(lib->photo(2).width, 23);
  EXPECT_EQ(lib->photo(2).channels, 3);
}

TEST(PhotoLibrary, RefusesAMissingFolderAnEmptyOneAndABadImageByName) {
  anv1::test::TempDir dir("anv1-photos-bad");
  auto refused = [](const fs::path& folder, const std::string& needle) {
    try {
      (void)PhotoLibrary::load(folder);
      ADD_FAILURE() << "loaded " << folder;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  };
  refused(dir.path / "missing", "is not a folder");
  refused(dir.path, "holds no .png, .jpg or .jpeg file");
  std::ofstream(dir.path / "broken.jpg") << "JFIF? no";
  refused(dir.path, "broken.jpg");
  fs::remove(dir.path / "broken.jpg");
  anv1::write_png(banded(12, 40), dir.path / "tiny.png");
  refused(dir.path, "at least 16 pixels on a side");
}

TEST(PhotoTexture, SurfacesKeepTheClutterRuleAndObjectsAreGrey) {
  Photos p;
  const auto lib = PhotoLibrary::load(p.dir.path);
  ASSERT_GT(max_saturation(lib->photo(0)), 0.8);
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Rng a(seed), b(seed);
    const auto wall = anv1::photo_texture(*lib, a, PhotoUse::Surface);
    ASSERT_EQ(wall->width, anv1::kPhotoTextureSide);
    ASSERT_EQ(wall->height, anv1::kPhotoTextureSide);
    // HSV through 8 bits: within one level of the cap.
    EXPECT_LE(max_saturation(*wall), anv1::kSurfaceSaturationCap + 0.02) << seed;
    // A pure function of the rng's state.
    EXPECT_EQ(anv1::photo_texture(*lib, b, PhotoUse::Surface)->data, wall->data);
    Rng c(seed);
    const auto object = anv1::photo_texture(*lib, c, PhotoUse::Object);
    for (std::size_t i = 0; i < object->data.size(); i += 3) {
      ASSERT_EQ(object->data[i], object->data[i + 1]);
      ASSERT_EQ(object->data[i], object->data[i + 2]);
      ASSERT_GE(object->data[i], 140);
    }
  }
  // Another draw, another crop.
  Rng a(1), b(2);
  EXPECT_NE(anv1::photo_texture(*lib, a, PhotoUse::Surface)->data,
            anv1::photo_texture(*lib, b, PhotoUse::Surface)->data);
}

anv1::HeadWorldConfig small_world() {
  anv1::HeadWorldConfig c;
  c.width = c.height = 48;
  return c;
}

TEST(PhotoRendering, APhotoShowsAndTheSamePixelsRenderAlikeWhateverWasUploadedBefore) {
  Photos p;
  const auto lib = PhotoLibrary::load(p.dir.path);
  anv1::HeadWorld w(small_world());
  w.set_pose(0.0, -0.3);  // the front wall
  SceneLook look;
  w.set_look(look);
  const Image plain = w.render();
  Rng r1(3), r2(4);
  const auto photo_a = anv1::photo_texture(*lib, r1, PhotoUse::Surface);
  const auto photo_b = anv1::photo_texture(*lib, r2, PhotoUse::Surface);
  ASSERT_NE(photo_a->data, photo_b->data);
  look.photos.backdrop = photo_a;
  w.set_look(look);
  const Image with_a = w.render();
  EXPECT_NE(with_a.data, plain.data);
  look.photos.backdrop = photo_b;
  w.set_look(look);
  const Image with_b = w.render();
  EXPECT_NE(with_b.data, with_a.data);
  // A copy of photo a's pixels (another pointer) after b was uploaded: photo a's picture again.
  look.photos.backdrop = std::make_shared<Image>(*photo_a);
  w.set_look(look);
  EXPECT_EQ(w.render().data, with_a.data);
  // A fresh world that only ever saw photo a agrees.
  anv1::HeadWorld fresh(small_world());
  fresh.set_pose(0.0, -0.3);
  fresh.set_look(look);
  EXPECT_EQ(fresh.render().data, with_a.data);
  // Without photos, the plain room is back.
  w.set_look(SceneLook{});
  EXPECT_EQ(w.render().data, plain.data);
}

TEST(PhotoRendering, AnObjectPhotoShowsOnTheObjectAndAWrongSizedPhotoIsRefused) {
  Photos p;
  const auto lib = PhotoLibrary::load(p.dir.path);
  anv1::HeadWorld w(small_world());
  w.reset(anv1::StartSide::Center, 2);
  const Image plain = w.render();
  SceneLook look;
  Rng r(9);
  look.photos.object = anv1::photo_texture(*lib, r, PhotoUse::Object);
  w.set_look(look);
  EXPECT_NE(w.render().data, plain.data);
  look.photos.table = std::make_shared<Image>(32, 32, 3);
  try {
    w.set_look(look);
    FAIL() << "a 32x32 photo was taken";
  } catch (const anv1::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("SceneLook.photos.table must be a 256x256 RGB image, got 32x32x3"),
              std::string::npos)
        << e.what();
  }
}

anv1::DatasetConfig photo_config(const fs::path& out, const fs::path& images) {
  anv1::DatasetConfig c;
  c.out = out.string();
  c.count = 30;
  c.size = 32;
  c.seed = 11;
  c.sheet_tiles = 0;
  c.scene = anv1::DatasetScene::Mixed;
  c.textured_fraction = 0.3;
  c.photo_fraction = 0.4;
  c.images = images.string();
  return c;
}

std::string read(const fs::path& p) { return anv1::read_file(p); }

TEST(PhotoDataset, MixedRoomsKeepTheirImagesAndPhotoRoomsRepeatAtAnyThreadCount) {
  Photos p;
  anv1::test::TempDir out("anv1-photo-dataset");
  anv1::DatasetConfig with = photo_config(out.path / "with", p.dir.path);
  anv1::DatasetConfig with2 = with;
  with2.out = (out.path / "with2").string();
  with2.threads = 2;
  anv1::DatasetConfig without = with;
  without.out = (out.path / "without").string();
  without.photo_fraction = 0.0;
  without.images.clear();
  const auto a = anv1::render_dataset(with);
  (void)anv1::render_dataset(with2);
  const auto b = anv1::render_dataset(without);
  EXPECT_GT(a.photo, 3);
  EXPECT_GT(a.textured, 3);
  EXPECT_EQ(b.photo, 0);
  EXPECT_EQ(a.textured, b.textured);  // one draw picks the room: textured images stay textured
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const auto& s = a.samples[i];
    EXPECT_EQ(read(out.path / "with" / s.file), read(out.path / "with2" / s.file)) << s.file;
    if (!s.photo) {
      EXPECT_EQ(read(out.path / "with" / s.file), read(out.path / "without" / s.file)) << s.file;
    } else {
      EXPECT_FALSE(b.samples[i].textured) << s.file;  // the photo share comes out of the plain rooms
    }
  }
  const std::string labels = read(out.path / "with" / "labels.csv");
  EXPECT_NE(labels.find(",photo\n"), std::string::npos);
  const std::string info = read(out.path / "with" / "dataset.json");
  EXPECT_NE(info.find("\"photos_in_library\": 3"), std::string::npos) << info;
}

// Depth along the camera's axis at the world's current pose.
double axis_depth(const anv1::HeadWorld& w, const std::array<double, 3>& p) {
  const auto cam = w.camera_position(), ahead = w.unproject(0.5, 0.5, 1.0);
  double d = 0;
  for (std::size_t k = 0; k < 3; ++k) d += (p[k] - cam[k]) * (ahead[k] - cam[k]);
  return d;
}

TEST(PhotoDataset, DistractorsAreDesaturatedAndStandBehindTheObject) {
  Photos p;
  const auto lib = PhotoLibrary::load(p.dir.path);
  anv1::DatasetConfig photo = photo_config("unused", p.dir.path);
  photo.scene = anv1::DatasetScene::Photo;
  anv1::DatasetConfig textured = photo;
  textured.scene = anv1::DatasetScene::Textured;
  textured.images.clear();
  textured.photo_fraction = 0.0;
  anv1::HeadWorldConfig wc;
  wc.width = wc.height = photo.size;
  anv1::HeadWorld w(wc);
  Image im;
  int distractors = 0;
  for (long i = 0; i < 40; ++i) {
    const auto t = anv1::make_dataset_sample(w, textured, i, im);
    const auto s = anv1::make_dataset_sample(w, photo, i, im, lib.get());
    // The textured room's clutter first, then at most three distractors.
    ASSERT_GE(s.look.clutter.size(), t.look.clutter.size()) << i;
    ASSERT_LE(s.look.clutter.size(), t.look.clutter.size() + 3) << i;
    w.set_pose(s.yaw, s.pitch);
    for (std::size_t k = t.look.clutter.size(); k < s.look.clutter.size(); ++k, ++distractors) {
      const auto& c = s.look.clutter[k];
      const double mx = std::max({c.rgb[0], c.rgb[1], c.rgb[2]}), mn = std::min({c.rgb[0], c.rgb[1], c.rgb[2]});
      EXPECT_LE((mx - mn) / mx, 0.35 + 1e-9) << i;
      EXPECT_LE(axis_depth(w, c.position), 1.4 + 1e-9) << i;
      if (s.has_object && s.cell != anv1::Cell::None) {
        EXPECT_GE(axis_depth(w, c.position), axis_depth(w, s.object.position) + 0.12 - 1e-9) << i;
      }
    }
  }
  EXPECT_GT(distractors, 20);
}

TEST(PhotoDataset, SettingsThatCannotBeMetAreNamed) {
  Photos p;
  anv1::DatasetConfig c = photo_config("unused", p.dir.path);
  c.photo_fraction = 0.8;
  EXPECT_THROW(
      {
        try {
          c.validate();
        } catch (const anv1::ConfigError& e) {
          EXPECT_NE(std::string(e.what()).find("DatasetConfig.photo_fraction must be in [0, 1 - textured_fraction]"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      anv1::ConfigError);
  c.photo_fraction = 0.4;
  c.images.clear();
  EXPECT_THROW(c.validate(), anv1::ConfigError);
  c.images = p.dir.path.string();
  c.photo_fraction = 0.0;
  EXPECT_THROW(c.validate(), anv1::ConfigError);  // photographs that no image would use
  // A photo room without its library.
  c.photo_fraction = 0.4;
  anv1::HeadWorldConfig wc;
  wc.width = wc.height = c.size;
  anv1::HeadWorld w(wc);
  Image im;
  c.scene = anv1::DatasetScene::Photo;
  EXPECT_THROW(anv1::make_dataset_sample(w, c, 0, im), std::invalid_argument);
}

}  // namespace
