// The shipped model on a fresh set rendered here with a seed never used for training (the training
// seeds are in models/locnet.json): accuracy must stay above a threshold.
#include <gtest/gtest.h>

#include <filesystem>

#include "anv1/env/head_dataset.hpp"
#include "anv1/locnet/eval.hpp"
#include "support/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace anv1;

namespace {

const fs::path kCard = fs::path(ANV1_SOURCE_DIR) / "models" / "locnet.json";

// The shipped model's evaluation on 400 images rendered here with `seed` (never a seed of the card's)
// in `scene` rooms of `split`.
locnet::ClassificationReport evaluate_fresh(std::uint64_t seed, DatasetScene scene, TextureSplit split) {
  const auto c = locnet::read_card(kCard);
  EXPECT_NE(c.dataset_seed, static_cast<std::int64_t>(seed));
  EXPECT_NE(c.test_seed, static_cast<std::int64_t>(seed));
  DatasetConfig d;
  anv1::test::TempDir scratch("anv1-locnet-acc");
  d.out = (scratch.path / "d").string();
  d.count = 400;
  d.size = c.width;
  d.seed = seed;
  d.threads = 2;
  d.sheet_tiles = 0;
  d.scene = scene;
  d.split = split;
  render_dataset(d);
  locnet::LocNet net(locnet::LocNetConfig{kCard, 1, true});
  return locnet::evaluate(net, locnet::read_labels(d.out), 64);
}

}  // namespace

TEST(LocNetAccuracy, ShippedModelAbove95PercentOnAFreshRenderedSet) {
  const auto e = evaluate_fresh(777013, DatasetConfig{}.scene, DatasetConfig{}.split);  // the library's plain rooms
  EXPECT_EQ(e.total, 400);
  EXPECT_GE(e.accuracy, 0.95) << locnet::confusion_text(e);
  for (int k = 0; k < kNumCells; ++k) EXPECT_GE(e.per_class_accuracy[static_cast<std::size_t>(k)], 0.8) << cell_name(k);
}

// The held-out textured rooms (patterns and clutter training never drew, camera faults): the shipped
// model measured 95.30% on 2000 of them (the card) and 94.0% on these 400; this guards against a model
// that has lost them. Class 9 was the weak class there (87.5% of these 40), so it gets its own floor.
TEST(LocNetAccuracy, ShippedModelHoldsOnHeldOutTexturedRooms) {
  const auto e = evaluate_fresh(777014, DatasetScene::Textured, TextureSplit::Test);
  EXPECT_GE(e.accuracy, 0.91) << locnet::confusion_text(e);
  for (int k = 0; k < 9; ++k) EXPECT_GE(e.per_class_accuracy[static_cast<std::size_t>(k)], 0.8) << cell_name(k);
  EXPECT_GE(e.per_class_accuracy[9], 0.7) << locnet::confusion_text(e);
}
