// Images a user hands the CLI that cost more than they look: a small file declaring 30000 x 30000
// pixels is refused from its header (exit 2, one line, nothing decoded), and classify keeps one batch
// of decoded images, so many large photos cost one batch.
#include "cli_case.hpp"
#include "support/image_files.hpp"

namespace anv1::robustness {

using test::png_declaring;

TEST(ImageBounds, ClassifyRefusesAnImageDeclaringTooManyPixels) {
  Scratch s;
  const fs::path big = s.path / "big.png";
  atomic_write_file(big, png_declaring(30000, 30000));
  const std::string image = std::string(ANV1_SOURCE_DIR) + "/tests/data/locnet/ref_0.png";
  const CliResult r = run_cli("locnet classify '" + image + "' '" + big.string() + "'");
  expect_one_line_error(r, 2, "image '" + big.string() + "' is 30000x30000 pixels, more than the 67108864 (8192 x 8192)");
  EXPECT_EQ(r.out, "");  // nothing printed for the good image either
}

TEST(ImageBounds, ClassifyTakesManyImagesABatchAtATime) {
  const std::string image = std::string(ANV1_SOURCE_DIR) + "/tests/data/locnet/ref_0.png";
  std::string args;
  for (int k = 0; k < 40; ++k) args += " '" + image + "'";
  const CliResult r = run_cli("locnet classify --batch 8" + args);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("results").size(), 40u);
  EXPECT_EQ(j.at("results")[39].at("width"), j.at("results")[0].at("width"));
}

}  // namespace anv1::robustness
