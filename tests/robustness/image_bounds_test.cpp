// Images a user hands the CLI that cost more than they look: a small file declaring 30000 x 30000
// pixels is refused from its header (exit 2, one line, nothing decoded), and classify keeps one batch
// of decoded images, so many large photos cost one batch.
#include "cli_case.hpp"

namespace anv1::robustness {

namespace {

// A PNG that declares w x h grey pixels and holds none.
std::string png_declaring(std::uint32_t w, std::uint32_t h) {
  std::string b = "\x89PNG\r\n\x1a\n";
  b += std::string("\0\0\0\x0d", 4) + "IHDR";
  for (std::uint32_t v : {w, h})
    for (int shift = 24; shift >= 0; shift -= 8) b += static_cast<char>((v >> shift) & 0xFF);
  return b + std::string("\x08\x00\x00\x00\x00", 5) + std::string(68, '\0');
}

}  // namespace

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
