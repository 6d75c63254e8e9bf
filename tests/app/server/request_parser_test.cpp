#include "blendmetric/server/request_parser.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace blendmetric::server {
namespace {

const std::string kAnswer =
    R"({"assignment":"0123abcd","token":"deadbeef","phase":"hit","question":3,"choice":"a","rt_ms":1234.5})";
const std::string kSession =
    R"({"worker":"5f1e2d3c4b5a69788796a5b4","study_id":"s1","session_id":"x-1","token":""})";

int status_of(const std::string& body, int which) {
  try {
    if (which == 0) parse_answer_request(body);
    if (which == 1) parse_session_request(body);
    if (which == 2) parse_complete_request(body);
    return 200;
  } catch (const RequestError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    return e.status();
  }
}

TEST(RequestParser, ValidRequestsParse) {
  const AnswerRequest a = parse_answer_request(kAnswer);
  EXPECT_EQ(a.assignment, "0123abcd");
  EXPECT_FALSE(a.qualification);
  EXPECT_EQ(a.question, 3);
  EXPECT_EQ(a.choice, "a");
  EXPECT_DOUBLE_EQ(a.rt_ms, 1234.5);
  EXPECT_EQ(parse_session_request(kSession).worker, "5f1e2d3c4b5a69788796a5b4");
  // The page's id and the assignment it last held are optional; when given, they are ids.
  const SessionRequest s = parse_session_request(
      R"({"worker":"w1","token":"","assignment":"0123abcd","page":"9f8e7d6c5b4a3210"})");
  EXPECT_EQ(s.assignment, "0123abcd");
  EXPECT_EQ(s.page, "9f8e7d6c5b4a3210");
  EXPECT_EQ(parse_answer_request(kAnswer.substr(0, kAnswer.size() - 1) + R"(,"page":"p1"})").page,
            "p1");
  EXPECT_EQ(status_of(R"({"worker":"w1","page":"a b"})", 1), 400);
}

TEST(RequestParser, EachKindOfBadFieldIsA400WithAClearMessage) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"", "empty"},
      {"[1,2]", "must be a JSON object"},
      {"{\"assignment\":1}", "must be a string"},
      {R"({"assignment":"a","token":"t","phase":"hit","question":3,"choice":"a"})",
       "missing field 'rt_ms'"},
      {R"({"assignment":"a","token":"t","phase":"hit","question":0,"choice":"a","rt_ms":1})",
       "between 1 and 1000"},
      {R"({"assignment":"a","token":"t","phase":"hit","question":2.5,"choice":"a","rt_ms":1})",
       "integer"},
      {R"({"assignment":"a","token":"t","phase":"play","question":2,"choice":"a","rt_ms":1})",
       "phase"},
      {R"({"assignment":"../x","token":"t","phase":"hit","question":2,"choice":"a","rt_ms":1})",
       "characters"},
      {R"({"assignment":"a","token":"t","phase":"hit","question":2,"choice":"<script>","rt_ms":1})",
       "characters"},
      {R"({"assignment":"a","token":"t","phase":"hit","question":2,"choice":"a","rt_ms":-5})",
       "rt_ms"},
      {R"({"assignment":"a","token":"t","phase":"hit","question":2,"choice":"a","rt_ms":1,"extra":1})",
       "unknown field"},
  };
  for (const auto& [body, expect] : bad) {
    try {
      parse_answer_request(body);
      ADD_FAILURE() << "accepted: " << body;
    } catch (const RequestError& e) {
      EXPECT_EQ(e.status(), 400) << body;
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos)
          << body << " -> " << e.what();
    }
  }
  EXPECT_EQ(status_of(std::string(kMaxBodyBytes + 1, ' '), 0), 413);
  EXPECT_EQ(status_of(std::string(100000, '[') + std::string(100000, ']'), 0), 413);
}

// Mutation fuzzing: random byte flips, deletions, insertions, truncations and splices
// of valid bodies. The parser must accept (with every field valid) or refuse with a
// 400/413 RequestError — never crash, hang or throw anything else.
TEST(RequestParser, MutatedBodiesAreAcceptedValidOrRefusedWith4xx) {
  std::mt19937_64 rng(6);
  const std::string seeds[] = {kAnswer, kSession, R"({"assignment":"ab","token":"cd"})"};
  const std::string alphabet =
      std::string("{}[]\":,.-+eE0123456789 \\utruefalsenull") + '\0' + "\xff\xc3";
  int accepted = 0, refused = 0;
  for (int i = 0; i < 20000; ++i) {
    const int which = static_cast<int>(rng() % 3);
    std::string body = seeds[which];
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits && !body.empty(); ++k) {
      const size_t at = rng() % body.size();
      switch (rng() % 5) {
        case 0:
          body[at] = alphabet[rng() % alphabet.size()];
          break;
        case 1:
          body.erase(at, 1 + rng() % 4);
          break;
        case 2:
          body.insert(at, 1, alphabet[rng() % alphabet.size()]);
          break;
        case 3:
          body.resize(at);
          break;
        case 4:
          body.insert(at, seeds[rng() % 3].substr(0, rng() % 20));
          break;
      }
    }
    const int status = status_of(body, which);
    if (status == 200) {
      ++accepted;
      if (which == 0) {
        const AnswerRequest a = parse_answer_request(body);
        EXPECT_TRUE(is_safe_id(a.assignment) && is_safe_id(a.token) && is_safe_id(a.choice))
            << body;
        EXPECT_TRUE(a.question >= 1 && a.question <= 1000 && a.rt_ms >= 0 && a.rt_ms <= 3.6e6)
            << body;
      }
    } else {
      ++refused;
      EXPECT_TRUE(status == 400 || status == 413) << body;
    }
  }
  EXPECT_GT(accepted, 100);  // the mutations do not only produce garbage
  EXPECT_GT(refused, 10000);
}

}  // namespace
}  // namespace blendmetric::server
