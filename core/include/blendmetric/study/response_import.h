// Imports of judgments collected elsewhere into the responses format (responses.h), so
// `aggregate`, `learn` and `experiment` read them like answers from `blendmetric serve`.
//
// Mechanical Turk batch results (the "Download CSV" of a batch), one row per assignment:
//   WorkerId            -> worker
//   AssignmentId        -> hit (one worker's submission of the HIT)
//   WorkTimeInSeconds   read and checked (a number >= 0, or empty), but per ASSIGNMENT:
//                       it is not spread over the questions, so rt_ms stays unknown
//                       (empty) and the aggregation's time rule treats it as unknown
//   per question k = 1, 2, ... (12 in our HITs; the header decides how many, numbered
//   from 1 without gaps, each with all five columns):
//     Input.triplet_k   triplet id
//     Input.ref_k, Input.a_k, Input.c_k   expression ids, a and c as shown (A, C)
//     Answer.choice_k   a or c (either case): the shown panel picked
//     Input.control_k   optional: 1 for a control question (an earlier question of the
//                       HIT shown again with A and C swapped), 0 or empty otherwise
//   Every other column (HITId, Title, Reward, AcceptTime, AssignmentStatus, ...) is
//   ignored. Rows become questions 1..K of (worker, hit); qualification is false.
//
// jsPsych data (the CSV of `jsPsych.data.get().csv()`, e.g. saved by a lab's own page
// around our plugin): rows with trial_type "blendmetric-triplet" (app/web's triplet
// plugin) are read, every other trial (consent, instructions, preload, ...) is ignored.
// Our page records with each triplet trial the columns
//   worker, hit, question, triplet, ref, a, c, control, phase   (the trial's `data`)
//   choice ("a"/"c", as shown), rt (milliseconds)                  (the plugin's result)
// phase "qualification" marks an item of the qualification test; control is 1/0 or
// true/false (empty is 0); rt may be empty (unknown).
//
// Both readers parse defensively and check the result with check_responses.
// Errors: InputError "<file>:<line>: column '<name>': ..." (line of the header for a
// missing column).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "blendmetric/experiment/responses.h"

namespace blendmetric {

// Mechanical Turk batch results CSV -> responses, in file order (assignment by
// assignment, questions 1..K). Throws InputError on a missing column, an empty id, a
// bad choice, control or WorkTimeInSeconds, or no assignments.
std::vector<Response> import_mturk_results(const std::filesystem::path& path);
std::vector<Response> parse_mturk_results(const std::string& text, const std::string& file_name);

// jsPsych data CSV of our triplet plugin -> responses, in file order. Throws InputError on
// a missing column, an empty id, a bad choice, question, rt or control, or no triplet trials.
std::vector<Response> import_jspsych_data(const std::filesystem::path& path);
std::vector<Response> parse_jspsych_data(const std::string& text, const std::string& file_name);

}  // namespace blendmetric
