// Mechanical Turk batch results and jsPsych data into responses: hand-written files in
// the two exporters' layouts, the rows expected written out by hand, and bad input.
#include "blendmetric/study/response_import.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "blendmetric/io/input_error.h"

namespace blendmetric {
namespace {

// One expected row: worker, hit, question, triplet, ref, a, c, choice, rt (NaN = unknown),
// control, qualification.
struct Row {
  const char *worker, *hit;
  int question;
  const char *triplet, *ref, *a, *c;
  char choice;
  double rt_ms;
  bool control, qualification;
};

void expect_rows(const std::vector<Response>& got, const std::vector<Row>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i));
    const Response& r = got[i];
    const Row& w = want[i];
    EXPECT_EQ(r.worker, w.worker);
    EXPECT_EQ(r.hit, w.hit);
    EXPECT_EQ(r.question, w.question);
    EXPECT_EQ(r.triplet, w.triplet);
    EXPECT_EQ(r.ref, w.ref);
    EXPECT_EQ(r.a, w.a);
    EXPECT_EQ(r.c, w.c);
    EXPECT_EQ(r.choice, w.choice);
    if (std::isnan(w.rt_ms)) {
      EXPECT_TRUE(std::isnan(r.rt_ms)) << r.rt_ms;
    } else {
      EXPECT_EQ(r.rt_ms, w.rt_ms);
    }
    EXPECT_EQ(r.control, w.control);
    EXPECT_EQ(r.qualification, w.qualification);
  }
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

const double kUnknown = std::nan("");

// Two assignments of a two-question HIT, as the batch results download writes them:
// MTurk's own columns first (a quoted title with a comma), Input.* then Answer.*.
const std::string kMturkHeader =
    "\"HITId\",\"Title\",\"Reward\",\"WorkerId\",\"AssignmentId\",\"AssignmentStatus\","
    "\"WorkTimeInSeconds\",\"Input.triplet_1\",\"Input.ref_1\",\"Input.a_1\",\"Input.c_1\","
    "\"Input.triplet_2\",\"Input.ref_2\",\"Input.a_2\",\"Input.c_2\",\"Input.control_2\","
    "\"Answer.choice_1\",\"Answer.choice_2\"\r\n";
const std::string kMturk =
    kMturkHeader +
    "\"3XH1\",\"Faces, which is closer?\",\"$0.50\",\"W1\",\"A1\",\"Approved\",\"95\","
    "\"t0\",\"e0\",\"e1\",\"e2\",\"t0\",\"e0\",\"e2\",\"e1\",\"1\",\"a\",\"C\"\r\n"
    "\"3XH1\",\"Faces, which is closer?\",\"$0.50\",\"W2\",\"A2\",\"Submitted\",\"\","
    "\"t1\",\"e3\",\"e4\",\"e5\",\"t0\",\"e0\",\"e1\",\"e2\",\"0\",\"C\",\"a\"\r\n";

TEST(MturkImport, OneRowPerQuestionOfEachAssignment) {
  expect_rows(parse_mturk_results(kMturk, "batch.csv"),
              {{"W1", "A1", 1, "t0", "e0", "e1", "e2", 'a', kUnknown, false, false},
               {"W1", "A1", 2, "t0", "e0", "e2", "e1", 'c', kUnknown, true, false},
               {"W2", "A2", 1, "t1", "e3", "e4", "e5", 'c', kUnknown, false, false},
               {"W2", "A2", 2, "t0", "e0", "e1", "e2", 'a', kUnknown, false, false}});
}

TEST(MturkImport, WithoutControlColumnsNoQuestionIsAControl) {
  const std::string text =
      "WorkerId,AssignmentId,WorkTimeInSeconds,Answer.choice_1,Input.triplet_1,Input.ref_1,"
      "Input.a_1,Input.c_1\nW9,A9,12,A,t3,e1,e2,e3\n";
  expect_rows(parse_mturk_results(text, "b.csv"),
              {{"W9", "A9", 1, "t3", "e1", "e2", "e3", 'a', kUnknown, false, false}});
}

// kMturk with the cell `from` of its second data row (file line 3) replaced.
std::string with_line3(const std::string& from, const std::string& to) {
  std::string s = kMturk;
  const size_t at = s.find(from, s.find("\"W2\""));
  s.replace(at, from.size(), to);
  return s;
}

TEST(MturkImport, BadInputNamesFileLineAndColumn) {
  auto err = [](const std::string& text) {
    return error_of([&] { parse_mturk_results(text, "batch.csv"); });
  };
  EXPECT_EQ(err(with_line3("\"C\",\"a\"", "\"b\",\"a\"")),
            "batch.csv:3: column 'Answer.choice_1': 'b' is not 'a' or 'c'");
  EXPECT_EQ(err(with_line3("\"C\",\"a\"", "\"C\",\"\"")),
            "batch.csv:3: column 'Answer.choice_2': empty is not 'a' or 'c'");
  EXPECT_EQ(err(with_line3("\"W2\"", "\"\"")), "batch.csv:3: column 'WorkerId': empty");
  EXPECT_EQ(err(with_line3("\"A2\"", "\"\"")), "batch.csv:3: column 'AssignmentId': empty");
  EXPECT_EQ(err(with_line3("\"e3\"", "\"\"")), "batch.csv:3: column 'Input.ref_1': empty");
  EXPECT_EQ(err(with_line3("\"0\"", "\"yes\"")),
            "batch.csv:3: column 'Input.control_2': 'yes' is not 0 or 1");
  EXPECT_EQ(err(with_line3("\"Submitted\",\"\"", "\"Submitted\",\"-3\"")),
            "batch.csv:3: column 'WorkTimeInSeconds': negative time");
  // Missing required columns (the header is line 1).
  std::string no_answer = kMturk;
  no_answer.replace(no_answer.find("Answer.choice_2"), 15, "Answer.other_2");
  EXPECT_EQ(err(no_answer), "batch.csv:1: missing column 'Answer.choice_2'");
  std::string no_worker = kMturk;
  no_worker.replace(no_worker.find("WorkerId"), 8, "Worker");
  EXPECT_EQ(err(no_worker), "batch.csv:1: missing column 'WorkerId'");
  EXPECT_EQ(err("WorkerId,AssignmentId,WorkTimeInSeconds,Answer.choice_1\nW,A,1,a\n"),
            "batch.csv:1: missing column 'Input.triplet_1'");
  // A gap in the numbering would drop questions silently.
  std::string gap = kMturk;
  gap.replace(gap.find("Input.triplet_2"), 15, "Input.triplet_3");
  EXPECT_EQ(err(gap),
            "batch.csv:1: column 'Input.triplet_3': questions must be numbered 1..1 without gaps");
  EXPECT_EQ(err(kMturkHeader), "batch.csv: no assignments");
  // The rows must make sense as responses: a control repeats an earlier question swapped.
  const std::string bad_control = err(with_line3("\"0\"", "\"1\""));
  EXPECT_EQ(bad_control.rfind("batch.csv:3: ", 0), 0u) << bad_control;
  EXPECT_NE(bad_control.find("control"), std::string::npos) << bad_control;
}

// jsPsych.data.get().csv() of a lab session of our page: every cell quoted, CRLF, the
// union of all trials' keys as columns in first-seen order; consent, instructions and
// preload trials around two qualification and two HIT questions (the second a control).
const std::string kJspsych =
    "\"rt\",\"stimulus\",\"response\",\"phase\",\"trial_type\",\"trial_index\","
    "\"plugin_version\",\"time_elapsed\",\"view_history\",\"success\",\"worker\",\"hit\","
    "\"question\",\"triplet\",\"ref\",\"a\",\"c\",\"control\",\"choice\"\r\n"
    "\"2301\",\"<h2>Faces</h2><p>I agree, \"\"really\"\"</p>\",\"0\",\"consent\","
    "\"html-button-response\",\"0\",\"2.1.0\",\"2310\",\"\",\"\",\"\",\"\",\"\",\"\",\"\","
    "\"\",\"\",\"\",\"\"\r\n"
    "\"5120\",\"\",\"\",\"\",\"instructions\",\"1\",\"2.1.0\",\"7440\","
    "\"[{\"\"page_index\"\":0,\"\"viewing_time\"\":5120}]\",\"\",\"\",\"\",\"\",\"\",\"\","
    "\"\",\"\",\"\",\"\"\r\n"
    "\"88\",\"\",\"\",\"\",\"preload\",\"2\",\"2.1.0\",\"7530\",\"\",\"true\",\"\",\"\",\"\","
    "\"\",\"\",\"\",\"\",\"\",\"\"\r\n"
    "\"1500\",\"\",\"\",\"qualification\",\"blendmetric-triplet\",\"3\",\"1.0.0\",\"9040\","
    "\"\",\"\",\"P7\",\"qualification\",\"1\",\"q1\",\"e0\",\"e1\",\"e9\",\"0\",\"a\"\r\n"
    "\"1250\",\"\",\"\",\"qualification\",\"blendmetric-triplet\",\"4\",\"1.0.0\",\"10300\","
    "\"\",\"\",\"P7\",\"qualification\",\"2\",\"q2\",\"e9\",\"e8\",\"e0\",\"0\",\"c\"\r\n"
    "\"812\",\"\",\"\",\"hit\",\"blendmetric-triplet\",\"5\",\"1.0.0\",\"11120\",\"\",\"\","
    "\"P7\",\"h0003\",\"1\",\"t4\",\"e0\",\"e1\",\"e2\",\"0\",\"c\"\r\n"
    "\"640.5\",\"\",\"\",\"hit\",\"blendmetric-triplet\",\"6\",\"1.0.0\",\"11770\",\"\",\"\","
    "\"P7\",\"h0003\",\"2\",\"t4\",\"e0\",\"e2\",\"e1\",\"1\",\"a\"\r\n";

TEST(JspsychImport, ReadsOurTripletTrialsAndIgnoresTheRest) {
  expect_rows(parse_jspsych_data(kJspsych, "lab.csv"),
              {{"P7", "qualification", 1, "q1", "e0", "e1", "e9", 'a', 1500, false, true},
               {"P7", "qualification", 2, "q2", "e9", "e8", "e0", 'c', 1250, false, true},
               {"P7", "h0003", 1, "t4", "e0", "e1", "e2", 'c', 812, false, false},
               {"P7", "h0003", 2, "t4", "e0", "e2", "e1", 'a', 640.5, true, false}});
}

TEST(JspsychImport, AcceptsBooleanControlAndAnEmptyRt) {
  const std::string text =
      "trial_type,worker,hit,question,triplet,ref,a,c,control,phase,choice,rt\n"
      "blendmetric-triplet,P1,h1,1,t1,e1,e2,e3,false,hit,A,\n"
      "blendmetric-triplet,P1,h1,2,t1,e1,e3,e2,true,hit,C,400\n";
  expect_rows(parse_jspsych_data(text, "j.csv"),
              {{"P1", "h1", 1, "t1", "e1", "e2", "e3", 'a', kUnknown, false, false},
               {"P1", "h1", 2, "t1", "e1", "e3", "e2", 'c', 400, true, false}});
}

// kJspsych with the first occurrence of `from` on file line `line` replaced.
std::string jspsych_with(int line, const std::string& from, const std::string& to) {
  std::string s = kJspsych;
  size_t at = 0;
  for (int l = 1; l < line; ++l) at = s.find("\r\n", at) + 2;
  at = s.find(from, at);
  s.replace(at, from.size(), to);
  return s;
}

TEST(JspsychImport, BadInputNamesFileLineAndColumn) {
  auto err = [](const std::string& text) {
    return error_of([&] { parse_jspsych_data(text, "lab.csv"); });
  };
  EXPECT_EQ(err(jspsych_with(7, "\"c\"\r\n", "\"b\"\r\n")),
            "lab.csv:7: column 'choice': 'b' is not 'a' or 'c'");
  EXPECT_EQ(err(jspsych_with(7, "\"812\"", "\"-812\"")), "lab.csv:7: column 'rt': negative time");
  EXPECT_EQ(err(jspsych_with(7, "\"812\"", "\"fast\"")),
            "lab.csv:7: column 'rt': 'fast' is not a finite number");
  EXPECT_EQ(err(jspsych_with(5, "\"P7\"", "\"\"")), "lab.csv:5: column 'worker': empty");
  EXPECT_EQ(err(jspsych_with(8, "\"t4\"", "\"\"")), "lab.csv:8: column 'triplet': empty");
  EXPECT_EQ(err(jspsych_with(7, "\"1\",\"t4\"", "\"one\",\"t4\"")),
            "lab.csv:7: column 'question': 'one' is not an integer");
  EXPECT_EQ(err(jspsych_with(7, "\"hit\",\"blend", "\"practice\",\"blend")),
            "lab.csv:7: column 'phase': 'practice' is not 'hit' or 'qualification'");
  // Data of a page that did not record the question with the trial.
  std::string no_triplet = kJspsych;
  no_triplet.replace(no_triplet.find("\"triplet\""), 9, "\"item\"");
  EXPECT_EQ(err(no_triplet), "lab.csv:1: missing column 'triplet'");
  // Only other trial types: nothing to import is an error, not an empty file.
  std::string none = kJspsych;
  for (size_t at; (at = none.find("blendmetric-triplet")) != std::string::npos;)
    none.replace(at, 19, "other-plugin");
  EXPECT_EQ(err(none), "lab.csv: no trials of type 'blendmetric-triplet'");
  // The same question twice in one HIT.
  const std::string twice = err(jspsych_with(8, "\"2\",\"t4\"", "\"1\",\"t4\""));
  EXPECT_EQ(twice.rfind("lab.csv:8: ", 0), 0u) << twice;
}

}  // namespace
}  // namespace blendmetric
