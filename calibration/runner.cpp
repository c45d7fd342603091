// cargoslip calibration: the cached, concurrent evaluation runner (see runner.h).
#include "calibration/runner.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include "common/error.h"
#include "common/version.h"

namespace cs::calib {

Runner::Runner(std::vector<Evaluator*> evs, RunDatabase& db, RunnerOptions opt)
    : evs_(std::move(evs)), db_(db), opt_(std::move(opt)) {
  if (evs_.empty()) throw std::logic_error("Runner: no evaluator");
}

void Runner::print_progress(const EvalRecord& rec, long earlier) {
  // One line per finished run: which, how it went, and how long the rest of the budget would take
  // at the mean wall time of this process's runs so far, K at a time (an upper bound: a search
  // may end before its budget).
  ++done_;
  wall_sum_ += rec.result.wall_seconds;
  const long run_no = earlier + done_;  // this calibration's runs so far, an earlier process's included
  char buf[96];
  std::string of;
  std::string left;
  if (opt_.budget >= 0) {
    std::snprintf(buf, sizeof buf, " of %ld", opt_.budget);
    of = buf;
    const long remaining = opt_.budget - run_no;
    if (remaining > 0) {
      const double s = wall_sum_ / done_ * remaining / std::max(1, opt_.jobs);
      std::snprintf(buf, sizeof buf, "; budget left %ld runs, at most %.1f h at %d at once", remaining, s / 3600,
                    std::max(1, opt_.jobs));
      left = buf;
    }
  }
  std::fprintf(stderr, "calibration: run %ld%s: %s %s (%.1f s%s%s)%s\n", run_no, of.c_str(),
               describe_request(rec.params, rec.seed).c_str(),
               rec.result.status == EvalResult::Status::ok ? "ok" : "FAILED", rec.result.wall_seconds,
               rec.result.message.empty() ? "" : "; ", rec.result.message.c_str(), left.c_str());
}

std::vector<std::size_t> Runner::find_cached(const std::vector<RunJob>& jobs, const std::vector<std::string>& hashes,
                                             std::vector<std::optional<RunOutcome>>& out) {
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const EvalRequest& req = jobs[i].req;
    const std::string& hash = hashes[jobs[i].slot];
    bool dup = false;  // the same request twice in one batch runs once
    for (std::size_t j : todo)
      if (jobs[j].slot == jobs[i].slot && jobs[j].req.seed == req.seed && jobs[j].req.params == req.params) dup = true;
    if (dup) continue;
    if (auto r = db_.find(hash, req.params, req.seed)) {
      // (a hash covers its experiment's content, kind included: a run of another kind under it is
      // a damaged database, never a result to use)
      const std::string kind = evs_[jobs[i].slot]->kind();
      if (!r->experiment_kind.empty() && r->experiment_kind != kind)
        throw std::runtime_error("run database = " + db_.path().string() + ": run " + std::to_string(r->id) +
                                 " under experiment hash " + hash + " is of kind " + r->experiment_kind +
                                 ", not " + kind);
      out[i] = RunOutcome{*r, true};
      const std::string key = record_key(hash, r->params, r->seed);
      std::lock_guard<std::mutex> g(counted_mu_);
      if (hit_keys_.insert(key).second) ++hits_;
      // A run this calibration made before it was stopped spent budget then: it counts now too.
      if (!opt_.origin.empty() && r->origin == opt_.origin && counted_.insert(key).second) ++spent_;
    } else {
      todo.push_back(i);
    }
  }
  return todo;
}

void Runner::count_missing(std::vector<std::size_t>& todo) {
  // Missing: what the budget would have let run (a finished calibration's last batch, cut short
  // by its budget, misses nothing).
  const long room = opt_.budget < 0 ? static_cast<long>(todo.size()) : std::max(0L, opt_.budget - spent_.load());
  const long m = std::min(room, static_cast<long>(todo.size()));
  if (m > 0) {
    missing_ += m;
    offline_stopped_ = true;
  }
  todo.clear();
}

bool Runner::claim_budget() {
  long cur = spent_.load();
  while (opt_.budget < 0 || cur < opt_.budget) {
    if (spent_.compare_exchange_weak(cur, cur + 1)) {
      ++new_;
      return true;
    }
  }
  return false;
}

RunOutcome Runner::evaluate_and_record(const RunJob& job, const std::string& hash, int iteration, long earlier) {
  const EvalRequest& req = job.req;
  Evaluator& ev = *evs_[job.slot];
  auto t0 = std::chrono::steady_clock::now();
  EvalResult res = ev.evaluate(req);
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (res.wall_seconds <= 0) res.wall_seconds = wall;
  EvalRecord rec;
  rec.experiment_hash = hash;
  rec.experiment = ev.experiment_name();
  rec.experiment_kind = ev.kind();
  rec.code_version = cs::version();
  rec.origin = opt_.origin;
  rec.iteration = iteration;
  rec.params = req.params;
  rec.seed = req.seed;
  rec.result = std::move(res);
  db_.append(rec);
  auto stored = db_.find(hash, rec.params, rec.seed);
  RunOutcome outcome{stored ? *stored : rec, false};
  if (opt_.verbose) {
    std::lock_guard<std::mutex> g(print_mu_);
    print_progress(rec, earlier);
  }
  return outcome;
}

std::vector<std::optional<RunOutcome>> Runner::run(const std::vector<EvalRequest>& reqs, int iteration) {
  std::vector<RunJob> jobs;
  jobs.reserve(reqs.size());
  for (auto& r : reqs) jobs.push_back({0, r});
  return run_jobs(jobs, iteration);
}

std::vector<std::optional<RunOutcome>> Runner::run_jobs(const std::vector<RunJob>& reqs, int iteration) {
  std::vector<std::optional<RunOutcome>> out(reqs.size());
  std::vector<std::string> hashes;
  for (auto* ev : evs_) hashes.push_back(ev->experiment_hash());
  for (auto& j : reqs)
    if (j.slot >= evs_.size()) throw std::logic_error("Runner: no evaluator in slot " + std::to_string(j.slot));
  std::vector<std::size_t> todo = find_cached(reqs, hashes, out);
  if (opt_.offline && !todo.empty()) count_missing(todo);  // runs nothing: what is not there stays empty
  // Runs of an earlier process of this calibration met so far (read here, before any worker runs).
  const long earlier = spent_.load() - new_.load();
  std::atomic<std::size_t> next{0};
  std::mutex err_mu;
  std::exception_ptr err;
  std::atomic<bool> stop{false};
  auto worker = [&] {
    while (!stop.load()) {
      std::size_t t = next.fetch_add(1);
      if (t >= todo.size()) return;
      if (!claim_budget()) return;  // claim one unit of budget
      std::size_t i = todo[t];
      {
        std::lock_guard<std::mutex> g(counted_mu_);
        const std::string key = record_key(hashes[reqs[i].slot], reqs[i].req.params, reqs[i].req.seed);
        counted_.insert(key);
        hit_keys_.insert(key);  // made here: met again later, it is not a database hit
      }
      try {
        out[i] = evaluate_and_record(reqs[i], hashes[reqs[i].slot], iteration, earlier);
      } catch (...) {
        std::lock_guard<std::mutex> g(err_mu);
        if (!err) err = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  int k = std::max(1, std::min<int>(opt_.jobs, static_cast<int>(todo.size())));
  if (k == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int w = 0; w < k; ++w) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (err) std::rethrow_exception(err);
  // fill in duplicates within the batch
  for (std::size_t i = 0; i < reqs.size(); ++i)
    if (!out[i])
      if (auto r = db_.find(hashes[reqs[i].slot], reqs[i].req.params, reqs[i].req.seed)) out[i] = RunOutcome{*r, true};
  return out;
}

}  // namespace cs::calib
