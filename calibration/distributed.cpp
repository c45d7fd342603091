// cargoslip calibration: evaluations over launcher ranks through a claims file (see distributed.h).
#include "calibration/distributed.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "common/files.h"
#include "common/version.h"

namespace cs::calib {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const char* env_or(const char* a, const char* b = nullptr, const char* c = nullptr) {
  for (const char* n : {a, b, c})
    if (n)
      if (const char* v = std::getenv(n); v && *v) return v;
  return nullptr;
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string host_name() {
  char b[256] = {0};
  ::gethostname(b, sizeof b - 1);
  return b;
}

bool pid_alive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

struct Lock {
  int fd = -1;
  explicit Lock(const fs::path& p) {
    fd = ::open(p.c_str(), O_RDWR | O_CREAT, 0644);
    if (fd < 0) throw std::runtime_error("distributed: cannot open lock file " + p.string());
    while (::flock(fd, LOCK_EX) != 0 && errno == EINTR) {
    }
  }
  ~Lock() {
    ::flock(fd, LOCK_UN);
    ::close(fd);
  }
};

fs::path lock_of(const fs::path& q) {
  fs::path l = q;
  l.replace_extension(".lock");
  return l;
}

json load(const fs::path& q) {
  std::ifstream in(q);
  if (!in) return json::object();
  try {
    return json::parse(in);
  } catch (const std::exception&) {
    return json::object();  // written atomically, so only a foreign file gets here
  }
}

void save(const fs::path& q, const json& j) { write_file_atomic(q, j.dump(1) + "\n"); }

// Re-queue claims whose process is gone (this host) or whose lease ran out; true if any.
bool reclaim(json& q, const std::string& host, bool verbose) {
  bool changed = false;
  const double t = now_s();
  for (auto& task : q["tasks"]) {
    if (task.value("state", "") != "claimed") continue;
    const bool here = task.value("host", "") == host;
    const bool dead = here && !pid_alive(task.value("pid", 0L));
    const bool expired = t > task.value("lease_until", 0.0);
    if (dead || expired) {
      if (verbose)
        std::fprintf(stderr, "distributed: run %s of rank %d re-queued (%s)\n", task.value("key", "").c_str(),
                     task.value("rank", -1), dead ? "its process is gone" : "its lease expired");
      task["state"] = "queued";
      task["requeued"] = task.value("requeued", 0) + 1;
      task.erase("pid");
      changed = true;
    }
  }
  return changed;
}

}  // namespace

MpiEnv MpiEnv::detect() {
  MpiEnv m;
  const char* r = env_or("OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK");
  const char* s = env_or("OMPI_COMM_WORLD_SIZE", "PMI_SIZE");
  if (r && s) {
    m.rank = std::atoi(r);
    m.size = std::atoi(s);
    if (m.size < 1 || m.rank < 0 || m.rank >= m.size) m = MpiEnv{};
  }
  if (const char* sess = env_or("CARGOSLIP_SESSION", "PMIX_NAMESPACE", "OMPI_MCA_ess_base_jobid")) {
    m.session = sess;
  } else if (const char* j = env_or("OMPI_MCA_orte_ess_jobid", "PMI_JOBID")) {
    m.session = j;
  } else {
    m.session = "ppid-" + std::to_string(::getppid());
  }
  return m;
}

fs::path queue_path(const fs::path& db) {
  fs::path q = db;
  q += ".queue.json";
  return q;
}

// The coordinator's evaluator: queue, then wait for the result.
class Distributed::Dispatch : public Evaluator {
 public:
  explicit Dispatch(Distributed& d) : d_(d), host_(host_name()) {}
  EvalResult evaluate(const EvalRequest& req) override {
    const std::string key = record_key(d_.ev_.experiment_hash(), req.params, req.seed);
    {
      Lock l(lock_of(d_.queue_));
      json q = load(d_.queue_);
      bool have = false;
      for (auto& t : q["tasks"])
        if (t.value("key", "") == key) {
          have = true;
          if (t.value("state", "") == "error") t["state"] = "queued";  // asked again: run again
        }
      if (!have)
        q["tasks"].push_back({{"key", key}, {"params", req.params}, {"seed", req.seed}, {"state", "queued"},
                              {"attempts", 0}, {"requeued", 0}});
      save(d_.queue_, q);
    }
    const double t0 = now_s();
    for (;;) {
      std::this_thread::sleep_for(std::chrono::duration<double>(d_.opt_.poll_seconds));
      Lock l(lock_of(d_.queue_));
      json q = load(d_.queue_);
      bool changed = reclaim(q, host_, d_.opt_.verbose);
      for (auto& t : q["tasks"]) {
        if (t.value("key", "") != key) continue;
        const std::string st = t.value("state", "");
        if (st == "done") {
          if (changed) save(d_.queue_, q);
          return result_from_json(t["result"]);
        }
        if (st == "error") {
          if (changed) save(d_.queue_, q);
          throw std::runtime_error("distributed: rank " + std::to_string(t.value("rank", -1)) + " failed on " + key +
                                   ": " + t.value("error", ""));
        }
      }
      // Are there workers left to run it?
      int alive = 0, registered = 0;
      for (auto& [r, w] : q["workers"].items()) {
        ++registered;
        if (w.value("state", "") == "gone") continue;
        if (w.value("host", "") != host_ || pid_alive(w.value("pid", 0L))) ++alive;
      }
      if (changed) save(d_.queue_, q);
      // None alive: give up once every worker rank has registered (and died), or once the
      // start-up time has passed (a rank that never came).
      if (alive == 0 && (registered >= d_.env_.size - 1 || now_s() - t0 > d_.opt_.startup_seconds))
        throw std::runtime_error("distributed: no live worker rank left to run " + key + " (" +
                                 std::to_string(registered) + " registered)");
    }
  }
  std::string experiment_hash() const override { return d_.ev_.experiment_hash(); }
  std::vector<std::string> parameter_names() const override { return d_.ev_.parameter_names(); }
  std::map<std::string, double> base_material() const override { return d_.ev_.base_material(); }
  std::string kind() const override { return d_.ev_.kind(); }
  std::string experiment_name() const override { return d_.ev_.experiment_name(); }

 private:
  Distributed& d_;
  std::string host_;
};

Distributed::Distributed(Evaluator& ev, RunDatabase& db, MpiEnv env, DistributedOptions opt)
    : ev_(ev), db_(db), env_(std::move(env)), opt_(std::move(opt)) {
  if (!env_.distributed()) return;
  require(!db_.path().empty(), "db", "(in memory)", "ranks share the run database: give a file");
  queue_ = queue_path(db_.path());
  if (is_coordinator()) {
    // A new session: start the claims file afresh (an older launch's file is replaced).
    Lock l(lock_of(queue_));
    json q = load(queue_);
    if (q.value("session", "") != env_.session) {
      q = json{{"session", env_.session}, {"size", env_.size}, {"coordinator_pid", ::getpid()},
               {"host", host_name()}, {"finished", false}, {"started", now_s()},
               {"tasks", json::array()}, {"workers", json::object()}};
    } else {
      q["coordinator_pid"] = ::getpid();
      q["finished"] = false;
    }
    save(queue_, q);
    dispatch_ = std::make_unique<Dispatch>(*this);
  }
}

Distributed::~Distributed() {
  try {
    finish();
  } catch (...) {
  }
}

void Distributed::finish() {
  if (!is_coordinator() || finished_) return;
  finished_ = true;
  Lock l(lock_of(queue_));
  json q = load(queue_);
  if (q.value("session", "") != env_.session) return;
  q["finished"] = true;
  save(queue_, q);
}

Evaluator& Distributed::evaluator() { return dispatch_ ? static_cast<Evaluator&>(*dispatch_) : ev_; }

int Distributed::jobs(int requested) const {
  return is_coordinator() ? std::max(requested, env_.size - 1) : requested;
}

void Distributed::register_worker(const std::string& me, const std::string& host, long pid) {
  // Wait for the coordinator's session, then register.
  const double t0 = now_s();
  for (;;) {
    {
      Lock l(lock_of(queue_));
      json q = load(queue_);
      if (q.value("session", "") == env_.session) {
        q["workers"][me] = {{"pid", pid}, {"host", host}, {"state", "working"}, {"seen", now_s()}, {"ran", 0}};
        save(queue_, q);
        return;
      }
    }
    if (now_s() - t0 > opt_.startup_seconds)
      throw std::runtime_error("distributed: rank " + me + " saw no coordinator (rank 0) session in " +
                               queue_.string());
    std::this_thread::sleep_for(std::chrono::duration<double>(opt_.poll_seconds));
  }
}

namespace {

// A worker rank as the queue names it.
struct WorkerId {
  std::string host, me;  // `me`: the rank, as the queue's workers key
  long pid = 0;
  int rank = 0;
};

// A queued run claimed by a worker (none: key empty); stop: the worker leaves (a newer launch
// took over the queue, or the coordinator is done or gone).
struct Claim {
  std::string key;
  EvalRequest req;
  bool stop = false;
};

// Claim one queued run (marked claimed, under a lease); with none left and the coordinator done or
// gone, the worker is marked gone and stops.
Claim claim_task(const fs::path& queue, const std::string& session, const WorkerId& w, const DistributedOptions& opt) {
  Claim c;
  Lock l(lock_of(queue));
  json q = load(queue);
  if (q.value("session", "") != session) {  // a newer launch took over
    c.stop = true;
    return c;
  }
  bool changed = reclaim(q, w.host, opt.verbose);
  const bool finished = q.value("finished", false);  // the coordinator is done (or gave up)
  for (auto& t : q["tasks"]) {
    if (finished) break;
    if (t.value("state", "") != "queued") continue;
    c.key = t.value("key", "");
    c.req.params = t["params"].get<std::map<std::string, double>>();
    c.req.seed = t["seed"].get<std::uint64_t>();
    t["state"] = "claimed";
    t["rank"] = w.rank;
    t["pid"] = w.pid;
    t["host"] = w.host;
    t["lease_until"] = now_s() + opt.lease_seconds;
    t["attempts"] = t.value("attempts", 0) + 1;
    changed = true;
    break;
  }
  const bool coordinator_gone = q.value("host", "") == w.host && !pid_alive(q.value("coordinator_pid", 0L));
  if (c.key.empty() && (finished || coordinator_gone)) {
    q["workers"][w.me]["state"] = "gone";
    changed = true;
    c.stop = true;
  }
  if (changed) save(queue, q);
  return c;
}

// Run the claimed request and record it in the database (durable before it is marked done): the
// task's new fields, "done" with the result or "error" with the message.
json evaluate_and_record(Evaluator& ev, RunDatabase& db, const EvalRequest& req, const std::string& hash,
                         const std::string& origin, long& ran) {
  json done;
  try {
    const auto w0 = std::chrono::steady_clock::now();
    EvalResult res = ev.evaluate(req);
    if (res.wall_seconds <= 0)
      res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    EvalRecord rec;
    rec.experiment_hash = hash;
    rec.experiment = ev.experiment_name();
    rec.experiment_kind = ev.kind();
    rec.code_version = cs::version();
    rec.origin = origin;
    rec.params = req.params;
    rec.seed = req.seed;
    rec.result = res;
    db.append(rec);  // durable before it is marked done
    done = {{"state", "done"}, {"result", result_to_json(res)}};
    ++ran;
  } catch (const std::exception& ex) {
    done = {{"state", "error"}, {"error", ex.what()}};
  }
  return done;
}

// The task's end in the queue: its new state, and the worker's count and last sighting.
void report_task(const fs::path& queue, const std::string& key, const json& done, const WorkerId& w, long ran) {
  Lock l(lock_of(queue));
  json q = load(queue);
  for (auto& t : q["tasks"])
    if (t.value("key", "") == key) {
      for (auto& [k, v] : done.items()) t[k] = v;
      t["rank"] = w.rank;
      t.erase("pid");
    }
  q["workers"][w.me]["ran"] = ran;
  q["workers"][w.me]["seen"] = now_s();
  save(queue, q);
}

}  // namespace

long Distributed::work() {
  if (!is_worker()) return 0;
  const WorkerId w{host_name(), std::to_string(env_.rank), static_cast<long>(::getpid()), env_.rank};
  const std::string hash = ev_.experiment_hash();
  register_worker(w.me, w.host, w.pid);
  long ran = 0;
  for (;;) {
    const Claim c = claim_task(queue_, env_.session, w, opt_);
    if (c.stop) break;
    if (c.key.empty()) {
      std::this_thread::sleep_for(std::chrono::duration<double>(opt_.poll_seconds));
      continue;
    }
    const std::string& key = c.key;
    // Run it, renewing the lease meanwhile.
    std::mutex mu;
    std::condition_variable cv;
    bool running = true;
    std::thread beat([&] {
      std::unique_lock<std::mutex> g(mu);
      while (running) {
        if (cv.wait_for(g, std::chrono::duration<double>(opt_.lease_seconds / 4), [&] { return !running; })) break;
        Lock l(lock_of(queue_));
        json q = load(queue_);
        for (auto& t : q["tasks"])
          if (t.value("key", "") == key && t.value("state", "") == "claimed" && t.value("pid", 0L) == w.pid)
            t["lease_until"] = now_s() + opt_.lease_seconds;
        q["workers"][w.me]["seen"] = now_s();
        save(queue_, q);
      }
    });
    json done = evaluate_and_record(ev_, db_, c.req, hash, opt_.origin + " rank " + w.me, ran);
    {
      std::lock_guard<std::mutex> g(mu);
      running = false;
    }
    cv.notify_all();
    beat.join();
    report_task(queue_, key, done, w, ran);
    if (opt_.verbose)
      std::fprintf(stderr, "distributed: rank %d ran %s (%s)\n", env_.rank, key.c_str(),
                   done["state"].get<std::string>().c_str());
  }
  return ran;
}

}  // namespace cs::calib
