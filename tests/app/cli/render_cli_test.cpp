// render and stimuli from the command line: images of the asked size, one stimulus per
// expression, identical framing, and bad input refused without partial output.
#include <gtest/gtest.h>

#include <stb_image.h>

#include <algorithm>
#include <filesystem>

#include "support/cli_runner.h"

namespace blendmetric {
namespace {

using testing::expect_bad_input;
using testing::run_cli;
using testing::TempDir;

struct Png {
  int width = 0, height = 0;
  std::vector<unsigned char> rgba;
};

Png read_png(const std::filesystem::path& path) {
  Png p;
  int channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &p.width, &p.height, &channels, 4);
  if (data == nullptr) return p;
  p.rgba.assign(data, data + static_cast<size_t>(p.width) * p.height * 4);
  stbi_image_free(data);
  return p;
}

TEST(RenderCli, RendersTheAskedSizeWithAndWithoutOverlay) {
  TempDir dir;
  const auto clay = dir / "clay.png";
  auto r = run_cli("render --weights 0,1,0,0,0 --size 320x240 -o " + clay.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Png a = read_png(clay);
  EXPECT_EQ(a.width, 320);
  EXPECT_EQ(a.height, 240);
  const auto sal = dir / "saliency.png";
  r = run_cli(
      "render --weights 0,1,0,0,0 --size 320x240 --overlay saliency --isolines 8 --wireframe "
      "--landmarks -o " +
      sal.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("saliency"), std::string::npos);  // prints the range it used
  const Png b = read_png(sal);
  ASSERT_EQ(b.rgba.size(), a.rgba.size());
  EXPECT_NE(a.rgba, b.rgba);
}

TEST(RenderCli, StimuliAreOnePerExpressionAndFramedAlike) {
  TempDir dir;
  testing::write_text(
      dir / "e.csv",
      "id,happy,angry,sad,surprised,bored\nn,0,0,0,0,0\nh,1,0,0,0,0\ns.1,0,0,0,1,0\n");
  const auto out = dir / "stimuli";
  const auto r =
      run_cli("stimuli " + (dir / "e.csv").string() + " --size 128x160 -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"n.png", "h.png", "s.1.png"}) {
    const Png p = read_png(out / name);
    EXPECT_EQ(p.width, 128) << name;
    EXPECT_EQ(p.height, 160) << name;
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(out),
                          std::filesystem::directory_iterator()),
            3);
  // The top of the skull, which no target moves, sits on the same rows in every stimulus:
  // the 16 rows from the first one the head reaches are identical.
  const Png n = read_png(out / "n.png"), h = read_png(out / "h.png");
  const size_t row = 128 * 4;
  size_t top = 0;
  while (top < 160 && std::all_of(n.rgba.begin() + static_cast<long>(top * row),
                                  n.rgba.begin() + static_cast<long>((top + 1) * row),
                                  [](unsigned char c) { return c == 255; })) {
    ++top;
  }
  ASSERT_LT(top, 40u);  // the head reaches the top third
  EXPECT_TRUE(std::equal(n.rgba.begin() + static_cast<long>(top * row),
                         n.rgba.begin() + static_cast<long>((top + 16) * row),
                         h.rgba.begin() + static_cast<long>(top * row)));
  EXPECT_NE(n.rgba, h.rgba);
}

TEST(RenderCli, BadInputIsRefused) {
  TempDir dir;
  std::filesystem::create_directories(dir / "out");
  const auto png = dir / "out" / "f.png";
  expect_bad_input("render --size 12 -o " + png.string(), "--size: '12' is not WxH", png);
  expect_bad_input("render --overlay shiny -o " + png.string(),
                   "--overlay: unknown overlay 'shiny'", png);
  expect_bad_input("render --overlay distance -o " + png.string(), "give the --reference face",
                   png);
  expect_bad_input("render --background pink -o " + png.string(),
                   "--background: unknown background 'pink'", png);
  expect_bad_input("render --weights 1,1,0,0,0 -o " + png.string(), "constraint is simplex", png);
  testing::write_text(dir / "e.csv", "id,happy\na,0.5\nb/../x,0.2\n");
  expect_bad_input(
      "render --expressions " + (dir / "e.csv").string() + " --id zz -o " + png.string(),
      "no expression with id 'zz'", png);
  const auto folder = dir / "out" / "stimuli";
  expect_bad_input("stimuli " + (dir / "e.csv").string() + " -o " + folder.string(),
                   "expression id 'b/../x': stimulus ids may hold only", folder);
}

}  // namespace
}  // namespace blendmetric
