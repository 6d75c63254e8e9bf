// Load and crash test of `blendmetric serve` on loopback (not a unit test: a program
// that reports figures and fails on lost or duplicated answers).
//
//   blendmetric_load_test [--workers 200] [--answers 20000] [--pace-ms 0 [--lockstep]]
//                         [--kill-at F]
//
// Makes a study (28 sample-face expressions, 5,706 triplets, K = 20), starts the real
// server as a child process and lets `workers` simulated participants (threads) each
// take HITs one after another — session, qualification, 12 answers, complete — until
// `answers` answers are acknowledged. With --pace-ms each participant sends an answer
// that often on average (2000: a brisk human pace): people do not answer in step, so
// each starts at a random moment within the first interval and each interval is drawn
// from 0.8-1.2 x the pace (seeded per participant); with --lockstep they all start at
// once and keep exactly the pace, the worst case of every answer arriving in one burst. With
// --kill-at F the server is killed with SIGKILL once a share F of the answers is in, and restarted;
// participants retry what was not acknowledged. Every 10th answer is sent twice. At the end every
// acknowledged answer must be in the database with its choice, nothing else or twice,
// and PRAGMA integrity_check must pass. Bounded: it stops by itself.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "blendmetric/server/study_store.h"
#include "blendmetric/study/study_config.h"
#include "blendmetric/study/study_plan.h"
#include "support/cli_runner.h"
#include "support/study_fixture.h"

// After Eigen: <resolv.h>, pulled in by httplib, defines a macro `_res` that Eigen uses.
#include <httplib.h>

using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

std::atomic<int> g_port{0};
std::atomic<long> g_acked{0};

pid_t launch(const std::string& dir, int port) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string p = std::to_string(port);
    execl(BLENDMETRIC_CLI, BLENDMETRIC_CLI, "serve", dir.c_str(), "--port", p.c_str(),
          "--rate-limit", "1000000", "--threads", "16", "--connections-per-address", "0",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  httplib::Client c("127.0.0.1", port);
  for (int i = 0; i < 200 && !c.Get("/api/study"); ++i) usleep(25000);
  return pid;
}

// POSTs until the server answers (it may be down for a moment during the crash test).
httplib::Result post(const std::string& path, const json& body, const Clock::time_point deadline) {
  for (;;) {
    httplib::Client c("127.0.0.1", g_port.load());
    c.set_connection_timeout(2, 0);
    c.set_read_timeout(10, 0);
    auto r = c.Post(path.c_str(), body.dump(), "application/json");
    if (r || Clock::now() > deadline) return r;
    usleep(20000);
  }
}

struct Acked {
  std::string assignment;
  bool qualification;
  int question;
  std::string choice;
};

}  // namespace

int main(int argc, char** argv) {
  int workers = 200, pace_ms = 0;
  bool lockstep = false;
  long target = 20000;
  double kill_at = -1;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (!std::strcmp(argv[i], "--lockstep")) {
      lockstep = true;
    } else if (has_value && !std::strcmp(argv[i], "--workers")) {
      workers = std::atoi(argv[++i]);
    } else if (has_value && !std::strcmp(argv[i], "--answers")) {
      target = std::atol(argv[++i]);
    } else if (has_value && !std::strcmp(argv[i], "--pace-ms")) {
      pace_ms = std::atoi(argv[++i]);
    } else if (has_value && !std::strcmp(argv[i], "--kill-at")) {
      kill_at = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr, "load test: unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  blendmetric::testing::TempDir tmp;
  const std::string dir = (tmp / "study").string();
  blendmetric::testing::make_test_study(dir, 20, blendmetric::StudyType::kTriplet, 28);
  const blendmetric::StudyPlan plan =
      blendmetric::read_study_plan(std::filesystem::path(dir) / "plan.json");
  {
    // Every simulated participant comes from loopback, as a lab behind one address would:
    // no per-address limit on HITs starting at once (connections: see launch()).
    const auto config_path = std::filesystem::path(dir) / "study.json";
    blendmetric::StudyConfig config = blendmetric::read_study_config(config_path);
    config.max_unanswered_per_address = 0;
    config.hits_per_participant = 0;  // each simulated participant takes HIT after HIT
    blendmetric::write_study_config(config_path, config);
  }
  const int port = 20000 + static_cast<int>(getpid() % 20000);
  g_port = port;
  pid_t server = launch(dir, port);
  const auto deadline = Clock::now() + std::chrono::minutes(10);

  std::mutex m;
  std::vector<Acked> acked;
  std::vector<double> latency_ms;
  std::atomic<long> errors{0};
  const auto start = Clock::now();
  std::vector<std::thread> threads;
  for (int w = 0; w < workers; ++w) {
    threads.emplace_back([&, w] {
      const std::string worker = "load-" + std::to_string(w);
      bool qualified = false;
      std::vector<Acked> mine;
      std::vector<double> lat;
      long n = 0;
      std::mt19937 rng(static_cast<unsigned>(w) + 1);
      std::uniform_real_distribution<double> start_in(0.0, 1.0), interval(0.8, 1.2);
      const auto pace = std::chrono::duration<double, std::milli>(pace_ms);
      auto next_answer = Clock::now();
      if (pace_ms > 0 && !lockstep) {
        next_answer += std::chrono::duration_cast<Clock::duration>(pace * start_in(rng));
      }
      while (g_acked.load() < target && Clock::now() < deadline) {
        auto s = post("/api/session", {{"worker", worker}}, deadline);
        if (!s || s->status != 200) {
          ++errors;
          break;
        }
        const json session = json::parse(s->body);
        if (session.value("status", "") != "assigned") break;  // the study is full for this worker
        auto send = [&](bool qual, int q, const std::string& choice) {
          if (pace_ms > 0) std::this_thread::sleep_until(next_answer);
          const json body{{"assignment", session["assignment"]},
                          {"token", session["token"]},
                          {"phase", qual ? "qualification" : "hit"},
                          {"question", q},
                          {"choice", choice},
                          {"rt_ms", 900}};
          for (int copy = 0; copy < (++n % 10 == 0 ? 2 : 1); ++copy) {
            const auto t0 = Clock::now();
            auto r = post("/api/answer", body, deadline);
            lat.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
            if (!r || r->status != 200) {
              ++errors;
              return;
            }
            if (copy == 0) {
              mine.push_back({session["assignment"], qual, q, choice});
              ++g_acked;
            }
          }
          if (pace_ms > 0) {
            next_answer +=
                std::chrono::duration_cast<Clock::duration>(lockstep ? pace : pace * interval(rng));
          }
        };
        if (!qualified) {
          for (size_t i = 0; i < plan.qualification.size(); ++i) {
            send(true, static_cast<int>(i) + 1, std::string(1, plan.qualification[i].answer));
          }
          qualified = true;
        }
        for (const auto& q : session["hit"]["questions"])
          send(false, q["question"], (w + q["question"].get<int>()) % 2 ? "a" : "c");
        post("/api/complete", {{"assignment", session["assignment"]}, {"token", session["token"]}},
             deadline);
      }
      std::lock_guard lock(m);
      acked.insert(acked.end(), mine.begin(), mine.end());
      latency_ms.insert(latency_ms.end(), lat.begin(), lat.end());
    });
  }
  bool killed = false;
  while (kill_at > 0 && !killed && g_acked.load() < target) {
    if (g_acked.load() >= kill_at * target) {
      kill(server, SIGKILL);
      waitpid(server, nullptr, 0);
      std::printf("killed the server (SIGKILL) after %ld acknowledged answers; restarting\n",
                  g_acked.load());
      server = launch(dir, port);
      killed = true;
    }
    usleep(2000);
  }
  for (auto& t : threads) t.join();
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  kill(server, SIGTERM);
  waitpid(server, nullptr, 0);

  blendmetric::server::StudyStore store((std::filesystem::path(dir) / "responses.sqlite").string());
  std::map<std::tuple<std::string, bool, int>, std::string> stored;
  for (const auto& r : store.all_answers())
    stored[{r.assignment, r.qualification, r.question}] = r.choice;
  long lost = 0, wrong = 0;
  for (const Acked& a : acked) {
    auto it = stored.find({a.assignment, a.qualification, a.question});
    if (it == stored.end()) {
      ++lost;
    } else if (it->second != a.choice) {
      ++wrong;
    }
  }
  const long extra = static_cast<long>(stored.size()) - static_cast<long>(acked.size()) + lost;
  std::sort(latency_ms.begin(), latency_ms.end());
  auto pct = [&](double p) {
    return latency_ms.empty() ? 0.0 : latency_ms[static_cast<size_t>(p * (latency_ms.size() - 1))];
  };
  const bool ok = store.integrity_ok();
  std::printf(
      "%d workers, %zu acknowledged answers (%zu requests incl. resends) in %.1f s = %.0f "
      "answers/s; answer latency "
      "p50 %.2f ms, p99 %.2f ms, max %.1f ms\nstored %zu: lost %ld, changed %ld, unacknowledged "
      "extra %ld; request "
      "errors %ld; integrity_check %s\n",
      workers, acked.size(), latency_ms.size(), seconds, acked.size() / seconds, pct(0.5),
      pct(0.99), latency_ms.empty() ? 0.0 : latency_ms.back(), stored.size(), lost, wrong, extra,
      errors.load(), ok ? "ok" : "FAILED");
  const bool pass =
      ok && lost == 0 && wrong == 0 && extra == 0 && static_cast<long>(acked.size()) >= target;
  std::printf("%s\n", pass ? "1 passed, 0 failed" : "0 passed, 1 failed");
  return pass ? 0 : 1;
}
