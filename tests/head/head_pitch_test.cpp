// The head world's second axis: Move Up/Down move HeadPitch by pitch_increment within the NAO's
// range, the camera follows (the object moves down in the image when the head looks up), and reset
// places the object in any of the 9 start cells.
#include <gtest/gtest.h>

#include <cstdint>

#include "head_test_scene.hpp"

namespace head_test {
namespace {

TEST(HeadWorldPitch, MoveUpTiltsTheCameraUpSoTheObjectMovesDownInTheImage) {
  HeadWorld w(small_config());
  w.place_object(red_box(1.0, 0.0, 0.5));
  const double v0 = w.ground_truth()->v;
  const Blob b0 = object_blob(w);
  const double p0 = w.pitch();
  w.apply(HeadCommand::MoveUp);
  EXPECT_NEAR(w.pitch(), p0 - w.config().pitch_increment, 0.005);  // NAO: positive pitch looks down
  EXPECT_NEAR(w.yaw(), 0.0, 0.005);                                // the yaw stays
  const double v1 = w.ground_truth()->v;
  const Blob b1 = object_blob(w);
  EXPECT_GT(v1, v0 + 0.1);  // v grows downwards
  EXPECT_GT(b1.v, b0.v + 0.1);
  EXPECT_NEAR(b1.v, v1, 1.5 / 64);  // the render follows the pitch, not only the label
  EXPECT_NEAR(b1.u, b0.u, 1.5 / 64);
  w.apply(HeadCommand::MoveDown);
  w.apply(HeadCommand::MoveDown);
  EXPECT_NEAR(w.pitch(), p0 + w.config().pitch_increment, 0.005);
  EXPECT_LT(w.ground_truth()->v, v0 - 0.1);
  EXPECT_LT(object_blob(w).v, b0.v - 0.1);
}

TEST(HeadWorldPitch, PitchStaysWithinTheNaoRange) {
  HeadWorld w(small_config());
  for (int i = 0; i < 10; ++i) w.apply(HeadCommand::MoveUp);
  EXPECT_NEAR(w.pitch(), anv1::nao_spec::kHeadPitchMin, 0.005);
  for (int i = 0; i < 20; ++i) w.apply(HeadCommand::MoveDown);
  EXPECT_NEAR(w.pitch(), anv1::nao_spec::kHeadPitchMax, 0.005);
}

TEST(HeadWorldPitch, ConfigRefusesABadPitchIncrement) {
  HeadWorldConfig c;
  c.pitch_increment = 0.0;
  EXPECT_THROW(c.validate(), anv1::ConfigError);
  c.pitch_increment = 1.5;
  EXPECT_THROW(c.validate(), anv1::ConfigError);
}

TEST(HeadWorldPitch, ResetPutsTheObjectInEveryStartCell) {
  HeadWorld w;  // the built-in scene: table and walls constrain the top and bottom rows
  for (int s = 0; s < anv1::kNumStartSides; ++s) {
    const auto side = static_cast<anv1::StartSide>(s);
    for (std::uint64_t seed = 0; seed < 300; ++seed) {  // enough seeds to meet the looks that fit no corner
      w.reset(side, seed);
      EXPECT_EQ(w.ground_truth()->cell, anv1::start_cell(side)) << anv1::start_side_name(side) << " seed " << seed;
      EXPECT_NEAR(w.pitch(), 0.0, 1e-12);
      EXPECT_TRUE(w.project_object().fully_in_view);
    }
  }
}

TEST(HeadWorldPitch, OneMovePerOffCentreAxisCentresFromEveryCell) {
  // The increment is chosen so that one step moves about one row (or column): from any start cell,
  // one move per axis on which the object is off-centre ends in the centre cell.
  HeadWorld w;
  for (int s = 0; s < anv1::kNumStartSides; ++s) {
    const auto side = static_cast<anv1::StartSide>(s);
    const Cell c = anv1::start_cell(side);
    for (std::uint64_t seed = 0; seed < 40; ++seed) {
      w.reset(side, seed);
      const int col = *anv1::cell_column(c), row = *anv1::cell_row(c);
      if (col == 0) w.apply(HeadCommand::MoveLeft);
      if (col == 2) w.apply(HeadCommand::MoveRight);
      if (row == 0) w.apply(HeadCommand::MoveUp);
      if (row == 2) w.apply(HeadCommand::MoveDown);
      EXPECT_EQ(w.ground_truth()->cell, Cell::Center) << anv1::start_side_name(side) << " seed " << seed;
    }
  }
}

}  // namespace
}  // namespace head_test
