// cargoslip calibration tests: the rig evaluator's checkpoints. An evaluation stopped part-way
// (as a killed calibration's) leaves its checkpoint; asked again, the evaluator resumes it, and
// the result is the one an uninterrupted evaluation gives, to the last bit.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <unistd.h>

#include "calibration/rig/rig_evaluator.h"
#include "common/error.h"
#include "common/files.h"

using namespace cs::calib;
namespace fs = std::filesystem;

namespace {
const std::string kRig = std::string(CARGOSLIP_SOURCE_DIR) + "/experiments/rig-test.toml";

std::size_t partial_checkpoints(const fs::path& dir) {
  std::size_t n = 0;
  if (!fs::exists(dir)) return 0;
  for (const auto& e : fs::directory_iterator(dir)) n += fs::exists(e.path() / "checkpoint.h5");
  return n;
}
}  // namespace

TEST(RigEvaluatorCheckpoints, AStoppedEvaluationResumesToTheUninterruptedResult) {
  EvalRequest req;
  req.params = {{"mu_s", 0.7}, {"mu_r", 0.6}};
  req.seed = 3;
  testing::internal::CaptureStderr();
  const EvalResult plain = make_rig_evaluator(kRig, 1)->evaluate(req);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << "an evaluator prints no progress unless asked";
  ASSERT_EQ(plain.status, EvalResult::Status::ok) << plain.message;

  const fs::path dir = fs::temp_directory_path() / ("cs_eval_ckpt_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  auto ev = make_rig_evaluator(kRig, 1);
  ev->set_checkpoints(dir.string(), 0);  // a checkpoint at every at-rest check
  // Stop the run once its first checkpoints are on disk (what a kill does to a calibration).
  std::atomic<bool> done{false};
  std::thread watcher([&] {
    while (!done && partial_checkpoints(dir) == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    cs::experiment::request_stop();
  });
  const EvalResult stopped = ev->evaluate(req);
  done = true;
  watcher.join();
  cs::experiment::clear_stop_request();
  ASSERT_EQ(stopped.status, EvalResult::Status::failed) << "the run ended before the stop";
  ASSERT_EQ(partial_checkpoints(dir), 1u);

  const EvalResult resumed = ev->evaluate(req);
  ASSERT_EQ(resumed.status, EvalResult::Status::ok) << resumed.message;
  EXPECT_EQ(resumed.values, plain.values);
  EXPECT_EQ(resumed.not_measurable, plain.not_measurable);
  EXPECT_EQ(partial_checkpoints(dir), 0u);  // a finished evaluation leaves nothing behind
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(RigEvaluatorCheckpoints, ANegativeIntervalIsAnError) {
  auto ev = make_rig_evaluator(kRig, 1);
  EXPECT_THROW(ev->set_checkpoints("/tmp/x", -5), cs::InputError);
}

// Asked for progress (a calibration's or grid's --progress-every), each run in flight reports its
// phases and, at the interval, its simulated time, particles and kinetic energy, on lines that
// start with the run's parameters and seed, so that K runs at once can be told apart in one log.
TEST(RigEvaluatorProgress, EveryLineNamesItsRun) {
  auto ev = make_rig_evaluator(kRig, 1);
  EXPECT_THROW(ev->set_progress(-1), cs::InputError);
  ev->set_progress(1e-3);
  EvalRequest req;
  req.params = {{"mu_s", 0.4}, {"mu_r", 0.3}};
  req.seed = 2;
  testing::internal::CaptureStderr();
  const EvalResult r = ev->evaluate(req);
  const std::string err = testing::internal::GetCapturedStderr();
  ASSERT_EQ(r.status, EvalResult::Status::ok) << r.message;
  const std::string label = "[mu_r=0.3 mu_s=0.4 seed=2] ";
  std::size_t lines = 0, updates = 0;
  for (std::size_t a = 0; a < err.size();) {
    const std::size_t e = err.find('\n', a);
    const std::string line = err.substr(a, e == std::string::npos ? std::string::npos : e - a);
    a = e == std::string::npos ? err.size() : e + 1;
    ++lines;
    EXPECT_EQ(line.rfind(label, 0), 0u) << line;
    updates += line.find("particles = ") != std::string::npos && line.find(" KE = ") != std::string::npos &&
               line.find("left <= ") != std::string::npos;
  }
  EXPECT_NE(err.find(label + "[fill] start: t = 0 s"), std::string::npos) << err.substr(0, 2000);
  EXPECT_NE(err.find(label + "[discharge] end ("), std::string::npos);
  EXPECT_GT(updates, 3u);
  EXPECT_GT(lines, updates);
}

// The run database keys runs by the experiment hash: editing a comment in the experiment file,
// or its layout, must keep the runs already made; changing a value must not.
TEST(RigEvaluatorHash, CommentsAndLayoutKeepTheHashAValueChangesIt) {
  const std::string text = cs::read_file(kRig);
  const fs::path dir = fs::temp_directory_path() / ("cs_eval_hash_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& body) {
    cs::write_file_atomic(dir / name, body);
    return (dir / name).string();
  };
  // Comments added and changed, blank lines and spacing changed.
  std::string edited = "# a new first line\n\n" + text;
  const auto pos = edited.find("\ndt =");
  ASSERT_NE(pos, std::string::npos);
  edited.insert(pos, "\n# the time step, commented again\n");
  edited.replace(edited.find("dt =", pos), 4, "dt   =");
  // The same file with the time step changed.
  std::string other = text;
  const auto p2 = other.find("\ndt =");
  const auto eol = other.find('\n', p2 + 1);
  other.replace(p2, eol - p2, "\ndt = 2e-5");

  const std::string h0 = make_rig_evaluator(kRig, 1)->experiment_hash();
  EXPECT_EQ(make_rig_evaluator(write("edited.toml", edited), 1)->experiment_hash(), h0);
  EXPECT_NE(make_rig_evaluator(write("other.toml", other), 1)->experiment_hash(), h0);
  fs::remove_all(dir);
}
