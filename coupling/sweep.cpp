// focusjet: parameter sweeps (see sweep.hpp).
#include "coupling/sweep.hpp"
#include "common/format.hpp"

#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/batch.hpp"
#include "common/parallel.hpp"
#include "common/stats.hpp"

namespace fj {

namespace {

struct Axis {
  std::string key;
  std::vector<double> values;
  bool integer = false;
};

struct Point {
  std::size_t index = 0;  ///< grid point
  int repeat = 0;
  std::vector<std::string> sets;
  std::string name;  ///< directory name
};

fs::path base_case_path(const Case& c) {
  fs::path p = c.str("sweep.case");
  if (p.is_relative()) {
    // relative to the sweep file first, then to the working directory
    const fs::path beside = c.file.parent_path() / p;
    if (fs::exists(beside)) return beside;
  }
  return p;
}

std::string fmt_value(double v, bool integer) {
  return integer ? std::to_string(std::llround(v)) : format_number(v, 12);
}

std::vector<Axis> axes_of(const Case& c, const Schema& schema) {
  std::vector<Axis> axes;
  for (const auto& r : c.records("sweep.axis")) {
    Axis a{r.str("key"), r.reals("values"), false};
    const KeySpec* k = schema.find(a.key);
    if (!k || (k->type != ValueType::Real && k->type != ValueType::Integer))
      throw c.error("sweep.axis", "axis key '" + a.key + "' is not a numeric case key");
    a.integer = k->type == ValueType::Integer;
    if (a.values.empty()) throw c.error("sweep.axis", "axis '" + a.key + "' has no values");
    for (const auto& b : axes)
      if (b.key == a.key)
        throw c.error("sweep.axis", "axis key '" + a.key + "' given twice; give each key once");
    if (c.user_set(a.key))
      throw c.error(a.key, "is both a sweep axis and set on the sweep itself; give it once");
    axes.push_back(a);
  }
  return axes;
}

/// The keys the sweep case itself sets outside [run] and [sweep] (in its file or by --set), as
/// overrides of every point: `focusjet sweep S --set scene.gravity_m_per_s2=0` applies to all.
std::vector<std::string> shared_sets(const Case& c) {
  std::vector<std::string> sets;
  for (const auto& [key, value] : c.values()) {
    if (key.rfind("run.", 0) == 0 || key.rfind("sweep.", 0) == 0 || !c.user_set(key)) continue;
    if (std::holds_alternative<std::vector<Record>>(value))
      throw c.error(key,
                    "a sweep cannot set a table array ([[...]]) for its points; set it in "
                    "the base case");
    sets.push_back(key + "=" + toml_value(value));
  }
  return sets;
}

std::vector<Point> points_of(const Case& c, const std::vector<Axis>& axes) {
  std::size_t n = 1;
  for (const auto& a : axes) n *= a.values.size();
  const int repeats = static_cast<int>(c.integer("sweep.repeats"));
  const std::string rkey = c.str("sweep.repeat_key");
  const std::vector<std::string> shared = shared_sets(c);
  std::vector<Point> pts;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t rest = i;
    std::vector<std::string> sets;
    for (auto a = axes.rbegin(); a != axes.rend(); ++a) {  // last axis varies fastest
      const std::size_t j = rest % a->values.size();
      rest /= a->values.size();
      sets.insert(sets.begin(), a->key + "=" + fmt_value(a->values[j], a->integer));
    }
    for (int r = 0; r < repeats; ++r) {
      Point p;
      p.index = i;
      p.repeat = r;
      p.sets = sets;
      p.sets.insert(p.sets.end(), shared.begin(), shared.end());
      if (repeats > 1 || c.user_set("sweep.repeat_key"))
        p.sets.push_back(rkey + "=" + std::to_string(c.integer("sweep.seed0") + r));
      std::ostringstream nm;
      nm << "p" << std::setw(4) << std::setfill('0') << i << "_r" << std::setw(2) << r;
      p.name = nm.str();
      pts.push_back(p);
    }
  }
  return pts;
}

void validate_sweep(const Case& c, const Registry& reg) {
  const Schema& schema = *c.schema;
  const auto axes = axes_of(c, schema);
  const fs::path base = base_case_path(c);
  if (c.integer("sweep.repeats") > 1) {
    const KeySpec* k = schema.find(c.str("sweep.repeat_key"));
    if (!k || k->type != ValueType::Integer)
      throw c.error("sweep.repeat_key", "'" + c.str("sweep.repeat_key") +
                                            "' is not an integer case key (e.g. granular.seed)");
  }
  // Every point must be a valid case: check them all before running any.
  for (const auto& p : points_of(c, axes)) {
    try {
      const Case pc = load_case(base, p.sets, schema);
      if (pc.str("run.kind") == "sweep")
        throw c.error("sweep.case", "the base case is itself a sweep");
      const Runner* r = reg.find(pc.str("run.kind"));
      if (r && r->validate) r->validate(pc);
    } catch (const CaseError& e) {
      throw c.error("sweep.case", "point " + p.name + ": " + e.what());
    }
  }
}

/// A key that measures the run itself (wall times, threads, peak memory), not its physics.
bool is_timing_key(const std::string& k) {
  return k == "wall_time_s" || k == "threads" || k.rfind("peak_memory", 0) == 0 ||
         (k.rfind("time_", 0) == 0 && k.size() > 2 && k.substr(k.size() - 2) == "_s");
}

void run_sweep(RunContext& ctx) {
  const Case& c = ctx.cfg;
  const auto axes = axes_of(c, *c.schema);
  const auto pts = points_of(c, axes);
  const fs::path base = base_case_path(c);
  const int threads = c.integer("sweep.threads_per_run") > 0
                          ? static_cast<int>(c.integer("sweep.threads_per_run"))
                          : ctx.threads;
  fs::create_directories(ctx.path("points"));
  std::vector<BatchJob> jobs;
  for (const auto& p : pts) jobs.push_back({p.name, base, p.sets, ctx.path("points") / p.name});
  BatchCounts cnt;
  const auto batch = run_batch(jobs, threads, ctx, &cnt);
  if (par::rank() != 0) return;  // rank 0 gathers and writes
  std::vector<nlohmann::json> results(pts.size());
  std::vector<std::string> status(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    results[i] = batch[i].summary;
    status[i] = batch[i].status;
  }
  const int reused = cnt.reused, ran = cnt.ran, failed = cnt.failed;

  ScopedTimer t(ctx.timers, "gather");
  // Numeric summary keys that every successful run has (physics only, not timings).
  std::vector<std::string> keys;
  std::set<std::string> seen;
  for (const auto& r : results)
    for (auto it = r.begin(); it != r.end(); ++it)
      if (it.value().is_number() && !is_timing_key(it.key()) && seen.insert(it.key()).second)
        keys.push_back(it.key());
  auto header = [&](std::ostream& os) {
    for (const auto& a : axes) os << a.key << ",";
  };
  atomic_write(ctx.path("sweep.csv"), [&](std::ostream& os) {
    os << "point,";
    header(os);
    os << "repeat,status";
    for (const auto& k : keys) os << "," << k;
    os << "\n" << std::setprecision(12);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      os << pts[i].name << ",";
      for (std::size_t a = 0; a < axes.size(); ++a)  // the axis values lead the point's sets
        os << pts[i].sets[a].substr(pts[i].sets[a].find('=') + 1) << ",";
      os << pts[i].repeat << "," << (status[i] == "reused" ? "ok" : status[i]);
      for (const auto& k : keys) {
        os << ",";
        if (results[i].contains(k) && results[i][k].is_number()) os << results[i][k].get<double>();
      }
      os << "\n";
    }
  });
  atomic_write(ctx.path("sweep_stats.csv"), [&](std::ostream& os) {
    os << "point,";
    header(os);
    os << "n_ok";
    for (const auto& k : keys) os << "," << k << "_mean," << k << "_std";
    os << "\n" << std::setprecision(12);
    std::map<std::size_t, std::vector<std::size_t>> by_point;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (results[i].value("status", "") == "ok") by_point[pts[i].index].push_back(i);
    for (const auto& [idx, runs] : by_point) {
      const Point& p0 = pts[runs.front()];
      os << "p" << std::setw(4) << std::setfill('0') << idx << std::setfill(' ') << ",";
      for (std::size_t a = 0; a < axes.size(); ++a)
        os << p0.sets[a].substr(p0.sets[a].find('=') + 1) << ",";
      os << runs.size();
      for (const auto& k : keys) {
        std::vector<double> x;
        for (auto i : runs)
          if (results[i].contains(k) && results[i][k].is_number())
            x.push_back(results[i][k].get<double>());
        const SampleStats st = sample_stats(x);
        os << ",";
        if (st.n) os << st.mean;
        os << ",";
        if (st.n) os << st.std;
      }
      os << "\n";
    }
  });
  ctx.summary.set("sweep_runs_total", pts.size());
  ctx.summary.set("sweep_runs_reused", reused);
  ctx.summary.set("sweep_runs_run", ran);
  ctx.summary.set("sweep_runs_failed", failed);
  ctx.summary.set("sweep_runs_incomplete", cnt.incomplete);  // results, reported as such
  ctx.log.info("sweep: " + std::to_string(pts.size()) + " runs (" + std::to_string(reused) +
               " reused, " + std::to_string(ran) + " run, " + std::to_string(failed) +
               " failed) -> " + ctx.path("sweep.csv").string());
  if (failed) throw RunRefused(std::to_string(failed) + " sweep runs failed; rerun to retry them");
}

}  // namespace

void register_sweep(Registry& r) {
  Schema& s = r.schema();
  s.string("sweep.case", "", {}, "base case file (relative to this file or the working dir)");
  auto axis = std::make_shared<Schema>(true);
  axis->string("key", std::nullopt, {}, "numeric case key to vary, e.g. scene.fill_height_m");
  axis->reals("values", std::nullopt, Range::any(), 0, "values of the key");
  s.table_array("sweep.axis", axis, "[[sweep.axis]] key = ..., values = [...] (a grid)");
  s.integer("sweep.repeats", 1, Range::closed(1, 1000), "runs per grid point");
  s.string("sweep.repeat_key", "granular.seed", {}, "integer key set to seed0 + repeat");
  s.integer("sweep.seed0", 1, Range::closed(0, 9.0e18), "value of the repeat key for repeat 0");
  s.integer("sweep.threads_per_run", 0, Range::closed(0, 4096),
            "OpenMP threads of each run (0 = the sweep's --threads)");
  Runner run;
  run.kind = "sweep";
  run.doc = "a grid of runs of a base case over case keys, with repeats; resumable";
  run.validate = [&r](const Case& c) {
    if (c.str("sweep.case").empty()) throw c.error("sweep.case", "a sweep needs a base case");
    validate_sweep(c, r);
  };
  run.physics = [](const Case& c) {
    std::vector<PhysicsItem> items;
    items.push_back({"base case " + c.str("sweep.case"), true, "see its own `focusjet check`"});
    return items;
  };
  run.run = run_sweep;
  r.add(std::move(run));
}

}  // namespace fj
