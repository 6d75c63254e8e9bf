// Judge mode in the Studio: the Inspector's Judge tab (which triplets, where answers go)
// and, while a session has a trial to show, the full-window question with the three faces
// (A, reference, C), answered by button or arrow/A/C keys. The logic is JudgeSession's.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "blendmetric/studio/face_view.h"
#include "blendmetric/studio/judge_session.h"
#include "blendmetric/studio/panel_context.h"
#include "blendmetric/studio/rig_document.h"

namespace blendmetric::studio {

class JudgePanel {
 public:
  // Draws the tab's contents into the current window.
  void draw_tab(RigDocument& doc, PanelContext& ctx);
  // Draws the full-window trial when a session of `doc` has one to show, else nothing.
  void draw_window(RigDocument& doc, PanelContext& ctx);
  // Starts a session on the document's expression set (3 or more faces): the triplets of
  // `triplets_file`, or `random_count` random ones when it is empty; answers are appended
  // to `responses_file`. Errors go to the status line.
  void start(RigDocument& doc, const std::string& triplets_file, const std::string& responses_file,
             int random_count, StudioCommands& app);
  // Answers the shown trial ('a' or 'c'), with the time since it was shown.
  void answer(const RigDocument& doc, char choice, StudioCommands& app);
  // Ends the session (the answers so far stay on disk) and says so in the status line.
  void stop(StudioCommands& app);
  // The session of `doc`; null when none runs (or it was of another document).
  const JudgeSession* session(const RigDocument& doc) const;

 private:
  // Drops a session of another document (its views point into that rig).
  void forget_other_document(const RigDocument& doc);

  std::unique_ptr<JudgeSession> session_;
  std::uint64_t session_document_ = 0;  // RigDocument::id() of the session
  std::unique_ptr<FaceView> views_[3];
  std::chrono::steady_clock::time_point trial_shown_;
  int trial_shown_index_ = -1;
  std::string triplets_, responses_ = "responses.csv";
  int random_count_ = 30;
};

}  // namespace blendmetric::studio
