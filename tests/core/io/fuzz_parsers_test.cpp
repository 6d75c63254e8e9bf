// Mutation fuzzing of the parsers for untrusted files (OBJ, CSV, responses, rig and
// metric JSON): thousands of seeded random corruptions of valid inputs must each parse
// or fail with InputError — never crash, hang, or throw anything else. Run under the
// asan preset, this also catches out-of-bounds reads.
#include <gtest/gtest.h>

#include <random>

#include "blendmetric/experiment/responses.h"
#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/embedded_assets.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/metric/learned_metric.h"
#include "blendmetric/rig/derived_targets.h"

namespace blendmetric {
namespace {

std::string mutate(const std::string& in, std::mt19937_64& rng) {
  std::string s = in;
  const char alphabet[] = "0123456789-+.eE/ \n\r\t,\"vfnan{}[]:#\\\x00\xff";
  const int edits = 1 + static_cast<int>(rng() % 6);
  for (int e = 0; e < edits; ++e) {
    const size_t pos = s.empty() ? 0 : rng() % (s.size() + 1);
    switch (rng() % 5) {
      case 0:  // replace a byte
        if (!s.empty()) s[std::min(pos, s.size() - 1)] = alphabet[rng() % (sizeof alphabet - 1)];
        break;
      case 1:  // insert a byte
        s.insert(s.begin() + static_cast<std::ptrdiff_t>(pos),
                 alphabet[rng() % (sizeof alphabet - 1)]);
        break;
      case 2:  // delete a run
        if (!s.empty()) s.erase(std::min(pos, s.size() - 1), 1 + rng() % 8);
        break;
      case 3: {  // duplicate a slice
        const size_t len = std::min<size_t>(s.size() - std::min(pos, s.size()), 1 + rng() % 40);
        s.insert(pos, s.substr(std::min(pos, s.size()), len));
        break;
      }
      default:  // truncate
        s.resize(pos);
    }
  }
  return s;
}

template <class Parse>
void fuzz(const std::string& seed_text, int iterations, Parse&& parse) {
  std::mt19937_64 rng(12345);
  int accepted = 0;
  for (int i = 0; i < iterations; ++i) {
    const std::string input = mutate(seed_text, rng);
    try {
      parse(input);
      ++accepted;
    } catch (const InputError&) {
    }  // anything else escapes and fails the test
  }
  // The mutations are small: some inputs must still parse (the harness is not vacuous).
  EXPECT_GT(accepted, 0);
}

TEST(Fuzz, ObjParser) {
  const std::string obj =
      "# test\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0.5\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\nf 1//1 "
      "3//1 4//1\nf -4 -3 -1\n";
  fuzz(obj, 4000, [](const std::string& s) {
    const Mesh m = parse_obj(s, "fuzz.obj");
    for (int i : m.polygon_indices) ASSERT_TRUE(i >= 0 && i < m.num_vertices());
    ASSERT_TRUE(m.vertices.allFinite());
  });
}

TEST(Fuzz, CsvAndResponses) {
  const std::string csv =
      "worker,hit,question,triplet,ref,a,c,choice,rt_ms,control,qualification\n"
      "w1,h1,1,q1,e1,e2,e3,a,1200,0,0\nw1,h1,2,q2,e2,e1,e3,c,,0,0\nw1,h1,3,q1,e1,e3,e2,c,900,1,0\n";
  fuzz(csv, 4000, [](const std::string& s) { parse_csv(s, "fuzz.csv"); });
  fuzz(csv, 4000, [](const std::string& s) { parse_responses(s, "fuzz.csv"); });
}

TEST(Fuzz, JsonFiles) {
  const std::string* metric = find_embedded_asset("metrics/ict-panels-v4.json");
  const std::string* preset = find_embedded_asset("presets/facs-emotions.json");
  ASSERT_TRUE(metric && preset);
  fuzz(*metric, 1500, [](const std::string& s) { parse_metric(s, "fuzz.json"); });
  fuzz(*preset, 1500, [](const std::string& s) { parse_derived_preset(s, "fuzz.json"); });
}

}  // namespace
}  // namespace blendmetric
