#include "blendmetric/experiment/responses.h"

#include <gtest/gtest.h>

#include <cmath>

#include "blendmetric/io/input_error.h"
#include "support/cli_runner.h"

namespace blendmetric {
namespace {

const std::string kHeader =
    "worker,hit,question,triplet,ref,a,c,choice,rt_ms,control,qualification\n";

std::string error_of(const std::string& text) {
  try {
    parse_responses(text, "r.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Responses, RoundTripKeepsEveryField) {
  std::vector<Response> rs(4);
  rs[0] = {"w1", "h0001", 1, "q0001", "e1", "e2", "e3", 'a', 1234.5, false, false};
  rs[1] = {"w1", "h0001", 2, "q0002", "e2", "e1", "e3", 'c', 0.0, false, false};
  // The control: q0001 again with a and c exchanged, time unknown.
  rs[2] = {"w1", "h0001", 3, "q0001", "e1", "e3", "e2", 'c', NAN, true, false};
  rs[3] = {"w,\"2\"", "qualification", 1, "qual01", "e1", "e2", "e3", 'a', 1.0 / 3.0, false, true};
  testing::TempDir dir;
  write_responses(dir / "responses.csv", rs);
  const std::string text = testing::read_text(dir / "responses.csv");
  EXPECT_EQ(text.substr(0, kHeader.size()), kHeader);
  std::vector<long> lines;
  const std::vector<Response> back = read_responses(dir / "responses.csv", &lines);
  ASSERT_EQ(back.size(), rs.size());
  EXPECT_EQ(lines, (std::vector<long>{2, 3, 4, 5}));
  for (size_t i = 0; i < rs.size(); ++i) {
    EXPECT_EQ(back[i].worker, rs[i].worker);
    EXPECT_EQ(back[i].hit, rs[i].hit);
    EXPECT_EQ(back[i].question, rs[i].question);
    EXPECT_EQ(back[i].triplet, rs[i].triplet);
    EXPECT_EQ(back[i].ref, rs[i].ref);
    EXPECT_EQ(back[i].a, rs[i].a);
    EXPECT_EQ(back[i].c, rs[i].c);
    EXPECT_EQ(back[i].choice, rs[i].choice);
    EXPECT_EQ(back[i].control, rs[i].control);
    EXPECT_EQ(back[i].qualification, rs[i].qualification);
    if (std::isnan(rs[i].rt_ms)) {
      EXPECT_TRUE(std::isnan(back[i].rt_ms));
    } else {
      EXPECT_EQ(back[i].rt_ms, rs[i].rt_ms);  // exact: shortest round-trip text
    }
  }
  // The unknown time is an empty cell.
  EXPECT_NE(text.find("w1,h0001,3,q0001,e1,e3,e2,c,,1,0\n"), std::string::npos);
  EXPECT_NE(text.find("w1,h0001,1,q0001,e1,e2,e3,a,1234.5,0,0\n"), std::string::npos);
  EXPECT_NE(text.find("\"w,\"\"2\"\"\",qualification,1,"), std::string::npos);
  EXPECT_EQ(back[2].chosen(), "e2");
}

TEST(Responses, ColumnsInAnyOrderAndUpperCaseChoice) {
  const auto rs = parse_responses(
      "choice,worker,hit,question,triplet,ref,a,c,rt_ms,control,qualification\n"
      "C,w,h,1,t,x,y,z,5,0,0\n",
      "r.csv");
  ASSERT_EQ(rs.size(), 1u);
  EXPECT_EQ(rs[0].choice, 'c');
  EXPECT_EQ(rs[0].chosen(), "z");
  EXPECT_EQ(rs[0].rt_ms, 5.0);
}

TEST(Responses, BadCellsNameFileLineAndColumn) {
  const std::string ok = "w,h,1,t,x,y,z,a,10,0,0\n";
  EXPECT_EQ(error_of(kHeader + ok + "w,h,2,t2,x,y,z,b,10,0,0\n"),
            "r.csv:3: column 'choice': 'b' is not 'a' or 'c'");
  EXPECT_EQ(error_of(kHeader + "w,h,1,t,x,y,z,a,fast,0,0\n"),
            "r.csv:2: column 'rt_ms': 'fast' is not a finite number");
  EXPECT_EQ(error_of(kHeader + "w,h,1,t,x,y,z,a,-3,0,0\n"),
            "r.csv:2: column 'rt_ms': negative response time");
  EXPECT_EQ(error_of(kHeader + "w,h,1.5,t,x,y,z,a,3,0,0\n"),
            "r.csv:2: column 'question': '1.5' is not an integer");
  EXPECT_EQ(error_of(kHeader + "w,h,1,t,x,y,z,a,3,yes,0\n"),
            "r.csv:2: column 'control': 'yes' is not 0 or 1");
  EXPECT_EQ(error_of(kHeader + "w,h,1,t,x,y,z,a,3,0,2\n"),
            "r.csv:2: column 'qualification': '2' is not 0 or 1");
  EXPECT_EQ(error_of(kHeader + ",h,1,t,x,y,z,a,3,0,0\n"), "r.csv:2: column 'worker': empty");
  EXPECT_EQ(error_of(kHeader + "w,h,1,t,x,y,z,a,3,0\n"), "r.csv:2: expected 11 cells, found 10");
  EXPECT_EQ(error_of("worker,hit,question,triplet,ref,a,c,choice,control,qualification\n"
                     "w,h,1,t,x,y,z,a,0,0\n"),
            "r.csv:1: missing column 'rt_ms'");
  EXPECT_EQ(error_of("worker,hit,question,triplet,ref,a,c,choice,rt_ms,control,qualification,x\n"
                     "w,h,1,t,x,y,z,a,1,0,0,7\n"),
            "r.csv:1: unknown column 'x'");
}

TEST(Responses, StructureErrorsNameTheLine) {
  // Same question twice in one HIT.
  EXPECT_EQ(error_of(kHeader + "w,h,1,t,x,y,z,a,1,0,0\nw,h,1,u,x,y,z,a,1,0,0\n"),
            "r.csv:3: worker 'w', HIT 'h': question 1 answered twice");
  // One triplet id with other expressions.
  EXPECT_EQ(error_of(kHeader + "w,h,1,t,x,y,z,a,1,0,0\nv,h,1,t,x,y,q,a,1,0,0\n"),
            "r.csv:3: triplet 't' shows other expressions than at line 2");
  // Repeated expression in a row.
  EXPECT_EQ(error_of(kHeader + "w,h,1,t,x,x,z,a,1,0,0\n"),
            "r.csv:2: triplet 't' needs three different expressions");
  // A control needs an earlier original with a and c exchanged.
  EXPECT_EQ(error_of(kHeader + "w,h,1,t,x,y,z,a,1,0,0\nw,h,2,t,x,y,z,a,1,1,0\n"),
            "r.csv:3: control question 2 (triplet 't') repeats no earlier question of HIT 'h' "
            "with A and C swapped");
  EXPECT_EQ(error_of(kHeader + "w,h,2,t,x,y,z,a,1,0,0\nw,h,1,t,x,z,y,a,1,1,0\n"),
            "r.csv:3: control question 1 (triplet 't') repeats no earlier question of HIT 'h' "
            "with A and C swapped");
  // The original must be in the same worker's HIT.
  EXPECT_NE(error_of(kHeader + "w,h,1,t,x,y,z,a,1,0,0\nv,h,2,t,x,z,y,a,1,1,0\n"), "");
  EXPECT_EQ(error_of(kHeader + "w,h,1,t,x,y,z,a,1,0,0\nw,h,2,t,x,z,y,a,1,1,0\n"), "");
  EXPECT_EQ(error_of(kHeader + "w,q,1,t,x,y,z,a,1,1,1\n"),
            "r.csv:2: a qualification item cannot be a control question");
}

TEST(Responses, CheckWithoutLinesNamesTheRow) {
  std::vector<Response> rs(2);
  rs[0] = {"w", "h", 1, "t", "x", "y", "z", 'a', 1, false, false};
  rs[1] = {"w", "h", 2, "t", "x", "y", "z", 'a', 1, true, false};
  try {
    check_responses(rs, "responses");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("responses: row 2: control question 2", 0), 0u)
        << e.what();
  }
  rs[1].a = "z";
  rs[1].c = "y";
  EXPECT_NO_THROW(check_responses(rs, "responses"));
}

}  // namespace
}  // namespace blendmetric
