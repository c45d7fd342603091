// cargoslip calibration: runs batches of evaluations through the run database: a point
// already in the database (same experiment hash, parameters, seed) is reused for free; new
// ones run K at a time on a std::thread pool, each recorded (durably) as soon as it finishes.
// The budget counts DEM evaluations of this calibration: the new ones, and those an earlier,
// stopped process of it made (met again in the database); other database hits are free.
// A joint calibration's runner has one evaluator per experiment (a slot each): a job names its
// slot, each run is kept under its own experiment's hash, and one budget covers them all.
#pragma once
#include <atomic>
#include <mutex>
#include <set>
#include <string>
#include <optional>

#include "calibration/evaluator.h"
#include "calibration/run_database.h"

namespace cs::calib {

struct RunnerOptions {
  int jobs = 1;        // K evaluations at once
  int threads = 1;     // threads each evaluation may use (told to the evaluator's factory)
  long budget = -1;    // new evaluations allowed (-1: unlimited)
  std::string origin;  // recorded with each new run
  bool verbose = false;
  // Nothing runs (`--from-database`): a request not in the database is left empty, counted in
  // missing() where the budget would have let it run, and ends the budget, so a search stops
  // where the database stops.
  bool offline = false;
};

struct RunOutcome {
  EvalRecord record;
  bool cached = false;
};

/// One evaluation of a joint runner: the request on the evaluator of slot `slot`.
struct RunJob {
  std::size_t slot = 0;
  EvalRequest req;
};

class Runner {
 public:
  Runner(Evaluator& ev, RunDatabase& db, RunnerOptions opt) : evs_{&ev}, db_(db), opt_(std::move(opt)) {}
  /// One evaluator per experiment (slot i: evs[i]; at least one).
  Runner(std::vector<Evaluator*> evs, RunDatabase& db, RunnerOptions opt);
  /// Evaluates the requests on the first slot's evaluator (results in request order); an entry is
  /// empty when the budget ran out before it could start. An exception from the evaluator
  /// propagates (after the other running evaluations have finished and been recorded).
  std::vector<std::optional<RunOutcome>> run(const std::vector<EvalRequest>& reqs, int iteration = 0);
  /// The same for jobs on any slot (K at a time over all of them).
  std::vector<std::optional<RunOutcome>> run_jobs(const std::vector<RunJob>& jobs, int iteration = 0);
  long new_evaluations() const { return new_.load(); }  // runs made by this process
  /// Distinct runs found in the database that this process did not make (each counted once,
  /// however often it is met again).
  long cache_hits() const { return hits_.load(); }
  /// Budget spent: the runs made here, plus the runs of the same calibration (same origin) that an
  /// earlier, stopped process made and this one met again as database hits, each counted once.
  /// So a resumed calibration spends its budget as the uninterrupted one would have, and ends
  /// where it would have ended.
  long spent() const { return spent_.load(); }
  bool budget_left() const { return !offline_stopped_.load() && (opt_.budget < 0 || spent_.load() < opt_.budget); }
  /// Offline: the requests that were not in the database (each counted once per request).
  long missing() const { return missing_.load(); }
  void set_budget(long b) { opt_.budget = b; }
  Evaluator& evaluator(std::size_t slot = 0) { return *evs_.at(slot); }
  std::size_t slots() const { return evs_.size(); }
  RunDatabase& database() { return db_; }
  const RunnerOptions& options() const { return opt_; }

 private:
  std::vector<Evaluator*> evs_;
  RunDatabase& db_;
  RunnerOptions opt_;
  std::atomic<long> new_{0}, hits_{0}, spent_{0}, missing_{0};
  std::atomic<bool> offline_stopped_{false};
  // Keys already counted in spent_ (so a run met again later is not counted twice).
  std::set<std::string> counted_;
  std::set<std::string> hit_keys_;  // keys counted in hits_ or made here, under counted_mu_
  std::mutex counted_mu_;
  // The requests found in the database (into out, hits counted) and the indices of those to run
  // (a request repeated in the batch once).
  std::vector<std::size_t> find_cached(const std::vector<RunJob>& jobs, const std::vector<std::string>& hashes,
                                       std::vector<std::optional<RunOutcome>>& out);
  // Offline: the requests to run are counted as missing (as far as the budget would have run them).
  void count_missing(std::vector<std::size_t>& todo);
  // One unit of budget for a new run (false: the budget is spent).
  bool claim_budget();
  // Run one request and record it (the database's copy of the record when it has one).
  RunOutcome evaluate_and_record(const RunJob& job, const std::string& hash, int iteration, long earlier);
  // Progress lines (verbose): finished runs and their wall time, under print_mu_.
  void print_progress(const EvalRecord& rec, long earlier);
  std::mutex print_mu_;
  long done_ = 0;
  double wall_sum_ = 0;
};

}  // namespace cs::calib
