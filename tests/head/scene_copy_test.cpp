// The abstract scene as bytes (src/env/head/scene_copy.hpp): a round trip keeps every field mjr_render
// reads and the receiver's own buffers; a scene that does not fit is refused.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "../../src/env/head/head_model.hpp"
#include "../../src/env/head/scene_copy.hpp"
#include "anv1/env/head_world.hpp"

using namespace anv1;
using namespace anv1::head_detail;

namespace {
struct Scenes {
  std::shared_ptr<const HeadModel> model = HeadModel::load("");
  const mjModel* m = model->impl().m;
  mjData* d = mj_makeData(m);
  mjvScene from, to;
  explicit Scenes(int to_maxgeom = 200) {
    mj_forward(m, d);
    mjv_defaultScene(&from);
    mjv_defaultScene(&to);
    mjv_makeScene(m, &from, 200);
    mjv_makeScene(m, &to, to_maxgeom);
    mjvOption opt;
    mjv_defaultOption(&opt);
    mjvCamera cam;
    mjv_defaultCamera(&cam);
    mjv_updateScene(m, d, &opt, nullptr, &cam, mjCAT_ALL, &from);
    from.flags[mjRND_SHADOW] = 0;
    from.framewidth = 3;
    from.lights[0].diffuse[1] = 0.25f;
  }
  ~Scenes() {
    mjv_freeScene(&from);
    mjv_freeScene(&to);
    mj_deleteData(d);
  }
};
}  // namespace

TEST(SceneCopy, ARoundTripKeepsEveryFieldAndTheReceiversBuffers) {
  Scenes s;
  ASSERT_GT(s.from.ngeom, 3);
  std::vector<unsigned char> bytes(scene_copy_size(s.m, 200));
  write_scene(s.from, s.m, bytes.data());
  mjvGeom* own = s.to.geoms;
  int* order = s.to.geomorder;
  read_scene(bytes.data(), s.m, s.to);
  EXPECT_EQ(s.to.geoms, own);
  EXPECT_EQ(s.to.geomorder, order);
  EXPECT_EQ(s.to.maxgeom, 200);
  ASSERT_EQ(s.to.ngeom, s.from.ngeom);
  EXPECT_EQ(std::memcmp(s.to.geoms, s.from.geoms, sizeof(mjvGeom) * static_cast<std::size_t>(s.from.ngeom)), 0);
  EXPECT_EQ(s.to.nlight, s.from.nlight);
  EXPECT_EQ(std::memcmp(s.to.lights, s.from.lights, sizeof(s.from.lights)), 0);
  EXPECT_EQ(std::memcmp(s.to.camera, s.from.camera, sizeof(s.from.camera)), 0);
  EXPECT_EQ(std::memcmp(s.to.flags, s.from.flags, sizeof(s.from.flags)), 0);
  EXPECT_EQ(s.to.framewidth, 3);
  EXPECT_EQ(s.to.scale, s.from.scale);
  EXPECT_EQ(s.to.stereo, s.from.stereo);
}

TEST(SceneCopy, AScenePastTheReceiversRoomIsRefused) {
  Scenes s(2);
  std::vector<unsigned char> bytes(scene_copy_size(s.m, 200));
  write_scene(s.from, s.m, bytes.data());
  EXPECT_THROW(read_scene(bytes.data(), s.m, s.to), MujocoError);
}
