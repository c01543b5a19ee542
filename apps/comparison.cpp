// focusjet: the comparison study (see comparison.hpp).
#include "apps/comparison.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <numbers>
#include <regex>
#include <sstream>

#include "analysis/field_compare.hpp"
#include "analysis/h5read.hpp"
#include "apps/batch.hpp"
#include "common/parallel.hpp"
#include "common/scene.hpp"
#include "coupling/mapping.hpp"
#include "granular/protocol/jet.hpp"

namespace fj {

namespace {

const char* kMedia[] = {"liquid",           "liquid_cavitation", "field",
                        "granular",         "granular_flat",     "liquid_sequence",
                        "granular_sequence"};

struct Job {
  /// liquid | liquid_cavitation | field | granular | granular_flat | liquid_sequence |
  /// granular_sequence
  std::string medium;
  coupling::ScenePoint pt;
  int repeat = 0;
  coupling::DemMapping dem;
  BatchJob batch;
  /// Index of the job whose prepared packing (stage checkpoint before the stop) this one starts
  /// from, or -1 (comparison.reuse_packing: one preparation per L_G, d and repeat for all H).
  long depends = -1;
};

/// The stage checkpoint a job at another H starts from: the state after the last stage before
/// the stop (granular/protocol/jet.hpp).
fs::path prepared_checkpoint(const fs::path& run_dir) {
  return fj::dem::protocol::prepared_checkpoint(run_dir);
}

fs::path case_path(const Case& c, const std::string& key) {
  fs::path p = c.str(key);
  if (p.empty()) return p;
  if (p.is_relative()) {
    const fs::path beside = c.file.parent_path() / p;
    if (fs::exists(beside)) return beside;
  }
  return p;
}

std::string mm(double v_m) {
  std::ostringstream os;
  os << std::setprecision(6) << v_m * 1e3;
  std::string s = os.str();
  for (char& ch : s)
    if (ch == '.') ch = 'p';
  return s;
}

std::string um(double v_m) {
  std::ostringstream os;
  os << std::setprecision(6) << v_m * 1e6;
  std::string s = os.str();
  for (char& ch : s)
    if (ch == '.') ch = 'p';
  return s;
}

/// The extra `--set` overrides of [[comparison.set]] for one medium.
std::vector<std::string> extra_sets(const Case& c, const std::string& medium) {
  std::vector<std::string> s;
  for (const auto& r : c.records("comparison.set"))
    if (r.str("medium") == medium) s.push_back(r.str("key") + "=" + r.str("value"));
  return s;
}

/// The end time of the sequence runs of one medium: the key's value, or (0) the last of
/// comparison.sequence_times_s; a negative key value switches that medium's sequences off.
double sequence_end_s(const Case& c, const std::string& key) {
  const double v = c.real(key);
  if (v < 0) return 0.0;
  if (v > 0) return v;
  const auto t = c.reals("comparison.sequence_times_s");
  return t.empty() ? 0.0 : *std::max_element(t.begin(), t.end());
}

/// The frame cadence of a sequence run that ends at `end_s`: the smallest spacing of the
/// non-negative sequence times up to `end_s` (so every requested frame is written), at most
/// `cap_s`; when fewer than three requested times fall in the run, end_s / 6 (a run cut short).
double sequence_interval_s(const Case& c, double end_s, double cap_s) {
  std::vector<double> t;
  for (double v : c.reals("comparison.sequence_times_s"))
    if (v >= 0 && v <= end_s * (1 + 1e-9)) t.push_back(v);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  double dt = cap_s;
  if (t.size() < 3) dt = std::min(dt, end_s / 6);
  for (std::size_t k = 1; k < t.size(); ++k) dt = std::min(dt, t[k] - t[k - 1]);
  return dt;
}

/// The jobs of a study. With `for_validation`, jobs that start from another job's checkpoint are
/// given without it (the checkpoint does not exist yet), so their case validates as a fresh one.
std::vector<Job> jobs_of(const Case& c, const fs::path& outdir, bool for_validation = false) {
  // Checkpoint paths handed to a run are absolute: a relative one would be read relative to that
  // run's base case file (granular/protocol resolves paths beside the case).
  const fs::path absdir = fs::absolute(outdir).lexically_normal();
  const Scene sc = scene_from(c);
  const auto fills = c.reals("comparison.fill_heights_m");
  const auto drops = c.reals("comparison.drop_heights_m");
  const auto diams = c.reals("comparison.particle_diameters_m");
  const int repeats = static_cast<int>(c.integer("comparison.repeats"));
  const fs::path liq = case_path(c, "comparison.liquid_case");
  const fs::path fld = case_path(c, "comparison.field_case");
  const fs::path gra = case_path(c, "comparison.granular_case");
  const fs::path cav = case_path(c, "comparison.liquid_cavitation_case");
  std::vector<Job> jobs;
  auto point = [&](double L, double H, double d) {
    coupling::ScenePoint p;
    p.tube_inner_diameter_m = sc.tube_inner_diameter_m;
    p.fill_height_m = L;
    p.drop_height_m = H;
    p.rebound_velocity_m_per_s = sc.rebound_velocity_m_per_s;
    p.particle_diameter_m = d;
    return p;
  };
  const bool reuse = c.boolean("comparison.reuse_packing");
  const auto liquid_drops = c.reals("comparison.liquid_drop_heights_m").empty()
                                ? drops
                                : c.reals("comparison.liquid_drop_heights_m");
  std::map<std::tuple<double, double, int>, long> first_of;  // (L, d, repeat) -> job at drops[0]
  for (double L : fills) {
    if (!fld.empty()) {  // the field right after the stop does not depend on H (scaled by U0)
      Job j{"field", point(L, drops.front(), diams.front()), 0, {}, {}};
      j.batch = {"field_LG" + mm(L), fld, coupling::liquid_sets(j.pt), {}};
      for (const auto& s : extra_sets(c, "field")) j.batch.sets.push_back(s);
      jobs.push_back(j);
    }
    for (double H : drops) {
      if (!liq.empty() &&
          std::find(liquid_drops.begin(), liquid_drops.end(), H) != liquid_drops.end()) {
        Job j{"liquid", point(L, H, diams.front()), 0, {}, {}};
        j.batch = {"liquid_LG" + mm(L) + "_H" + mm(H), liq, coupling::liquid_sets(j.pt), {}};
        for (const auto& s : extra_sets(c, "liquid")) j.batch.sets.push_back(s);
        jobs.push_back(j);
        if (!cav.empty()) {  // the same point with the cavitating bottom history (issue 5)
          Job jc{"liquid_cavitation", j.pt, 0, {}, {}};
          jc.batch = {
              "liquid_cavitation_LG" + mm(L) + "_H" + mm(H), cav, coupling::liquid_sets(jc.pt), {}};
          // the impulsive twin is the "liquid" run of this point
          // [[comparison.set]] of the liquid apply too (the same jet numerics), then its own
          jc.batch.sets = j.batch.sets;
          jc.batch.sets.push_back("jet.compare_with_impulse=false");
          for (const auto& s : extra_sets(c, "liquid_cavitation")) jc.batch.sets.push_back(s);
          jobs.push_back(jc);
        }
      }
      if (gra.empty()) continue;
      for (double d : diams)
        for (int r = 0; r < repeats; ++r) {
          Job j{"granular", point(L, H, d), r, {}, {}};
          j.dem = coupling::map_to_dem(j.pt, c.real("comparison.dem_tube_diameter_grains"),
                                       c.real("comparison.dem_packing_fraction"));
          std::ostringstream nm;
          nm << "granular_LG" << mm(L) << "_H" << mm(H) << "_d" << um(d) << "_r" << std::setw(2)
             << std::setfill('0') << r;
          j.batch = {nm.str(),
                     gra,
                     coupling::granular_sets(j.pt, j.dem, c.integer("comparison.seed0") + r),
                     {}};
          const auto key = std::make_tuple(L, d, r);
          if (H == drops.front() || !reuse) {
            first_of[key] = static_cast<long>(jobs.size());
          } else {
            j.depends = first_of.at(key);
            if (!for_validation)
              j.batch.sets.push_back(
                  "granular_jet.from_checkpoint=" +
                  prepared_checkpoint(absdir / "runs" / jobs[j.depends].batch.name).string());
          }
          if (r == 0 && H == drops.front() && !fld.empty()) {
            std::ostringstream v;
            v << std::setprecision(12) << c.real("comparison.field_time_s");
            j.batch.sets.push_back("granular_jet.snapshot_interval_s=" + v.str());
          }
          for (const auto& s : extra_sets(c, "granular")) j.batch.sets.push_back(s);
          jobs.push_back(j);
        }
    }
  }
  // The flat-surface reference (a flat granular surface gives no jet): the first point again with
  // granular.meniscus = "flat", from the settled packing of that point.
  if (!gra.empty() && c.boolean("comparison.flat_reference")) {
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      if (jobs[k].medium != "granular") continue;
      Job j = jobs[k];
      j.medium = "granular_flat";
      j.depends = static_cast<long>(k);
      j.batch.name = "granular_flat" + jobs[k].batch.name.substr(std::string("granular").size());
      std::vector<std::string> sets;
      for (const auto& st : j.batch.sets)
        if (st.rfind("granular_jet.snapshot_interval_s=", 0) != 0) sets.push_back(st);
      sets.push_back("granular.meniscus=flat");
      if (!for_validation)
        sets.push_back(
            "granular_jet.from_checkpoint=" +
            fj::dem::protocol::stage_checkpoint(absdir / "runs" / jobs[k].batch.name, "settle")
                .string());
      j.batch.sets = sets;
      jobs.push_back(j);
      break;
    }
  }
  // The image sequences of the paper's Figs. 2 and 4 (comparison.sequence_*): one liquid and one
  // granular run per (L_G, H) of the sequence grid, carried to the last frame time and writing
  // frames at a cadence that hits the requested times. A granular sequence run starts from the
  // prepared packing of the study's run at the same L_G when there is one.
  const auto seq_fills = c.reals("comparison.sequence_fill_heights_m");
  const auto seq_drops = c.reals("comparison.sequence_drop_heights_m");
  const double seq_liq_end = sequence_end_s(c, "comparison.sequence_liquid_end_time_s");
  const double seq_gra_end = sequence_end_s(c, "comparison.sequence_granular_end_time_s");
  auto num_str = [](double v) {
    std::ostringstream os;
    os << std::setprecision(12) << v;
    return os.str();
  };
  for (double L : seq_fills)
    for (double H : seq_drops) {
      if (!liq.empty() && seq_liq_end > 0) {
        Job j{"liquid_sequence", point(L, H, diams.front()), 0, {}, {}};
        j.batch = {
            "liquid_sequence_LG" + mm(L) + "_H" + mm(H), liq, coupling::liquid_sets(j.pt), {}};
        for (const auto& s : extra_sets(c, "liquid")) j.batch.sets.push_back(s);
        j.batch.sets.push_back("jet.measurement_time_s=" + num_str(seq_liq_end));
        j.batch.sets.push_back("jet.output_interval_s=" +
                               num_str(sequence_interval_s(c, seq_liq_end, 1e-3)));
        jobs.push_back(j);
      }
      if (!gra.empty() && seq_gra_end > 0) {
        const double d = diams.front();
        Job j{"granular_sequence", point(L, H, d), 0, {}, {}};
        j.dem = coupling::map_to_dem(j.pt, c.real("comparison.dem_tube_diameter_grains"),
                                     c.real("comparison.dem_packing_fraction"));
        j.batch = {"granular_sequence_LG" + mm(L) + "_H" + mm(H) + "_d" + um(d),
                   gra,
                   coupling::granular_sets(j.pt, j.dem, c.integer("comparison.seed0")),
                   {}};
        for (const auto& s : extra_sets(c, "granular")) j.batch.sets.push_back(s);
        for (const std::string k : {"measurement_time_s", "vjet_window_s"})
          j.batch.sets.push_back("granular_jet." + k + "=" + num_str(seq_gra_end));
        j.batch.sets.push_back("granular_jet.vjet_window_start_s=0");
        j.batch.sets.push_back("granular_jet.slice_times_s=[]");
        j.batch.sets.push_back("granular_jet.snapshot_interval_s=" +
                               num_str(sequence_interval_s(c, seq_gra_end, seq_gra_end)));
        const auto it = first_of.find(std::make_tuple(L, d, 0));
        if (reuse && it != first_of.end()) {
          j.depends = it->second;
          if (!for_validation)
            j.batch.sets.push_back(
                "granular_jet.from_checkpoint=" +
                prepared_checkpoint(absdir / "runs" / jobs[j.depends].batch.name).string());
        }
        jobs.push_back(j);
      }
    }
  for (auto& j : jobs) j.batch.dir = outdir / "runs" / j.batch.name;
  return jobs;
}

void validate_comparison(const Case& c) {
  if (c.str("comparison.liquid_case").empty() && c.str("comparison.granular_case").empty() &&
      c.str("comparison.field_case").empty())
    throw c.error("comparison.liquid_case",
                  "a comparison needs at least one of comparison.liquid_case, "
                  "comparison.field_case, comparison.granular_case");
  for (const char* k : {"comparison.fill_heights_m", "comparison.drop_heights_m",
                        "comparison.particle_diameters_m"})
    if (c.reals(k).empty()) throw c.error(k, "needs at least one value");
  for (double H : c.reals("comparison.liquid_drop_heights_m")) {
    const auto& d = c.reals("comparison.drop_heights_m");
    if (std::find(d.begin(), d.end(), H) == d.end())
      throw c.error("comparison.liquid_drop_heights_m",
                    "H = " + std::to_string(H) +
                        " m is not in comparison.drop_heights_m; allowed: a subset of it");
  }
  const std::map<std::string, std::string> kind_of = {
      {"comparison.liquid_case", "liquid.jet"},
      {"comparison.liquid_cavitation_case", "liquid.jet"},
      {"comparison.field_case", "liquid.pressure_impulse"},
      {"comparison.granular_case", "granular.jet"}};
  const auto jobs = jobs_of(c, "/nonexistent", true);
  const std::int64_t nmax = c.integer("comparison.dem_max_particles");
  for (const auto& j : jobs) {
    const std::string key = j.medium == "liquid_cavitation"    ? "comparison.liquid_cavitation_case"
                            : j.medium.rfind("liquid", 0) == 0 ? "comparison.liquid_case"
                            : j.medium == "field"              ? "comparison.field_case"
                                                               : "comparison.granular_case";
    if (j.medium == "granular_flat") continue;  // the case of its curved twin, validated
    const bool dem = j.medium == "granular" || j.medium == "granular_sequence";
    if (dem && j.dem.n_particles > nmax) {
      std::ostringstream os;
      os << "L_G = " << j.pt.fill_height_m << " m with d = " << j.pt.particle_diameter_m
         << " m maps to N = " << j.dem.n_particles << " grains in the scaled tube, above "
         << "comparison.dem_max_particles = " << nmax
         << "; allowed: raise that key, or lower comparison.dem_tube_diameter_grains";
      throw c.error("comparison.fill_heights_m", os.str());
    }
    if (dem && j.dem.n_particles < 50)
      throw c.error("comparison.fill_heights_m",
                    "L_G = " + std::to_string(j.pt.fill_height_m) + " m maps to only " +
                        std::to_string(j.dem.n_particles) +
                        " grains in the scaled tube; allowed: at least 50 (raise "
                        "comparison.dem_tube_diameter_grains or L_G)");
    try {
      const Case pc = load_case(j.batch.case_file, j.batch.sets, *c.schema);
      if (pc.str("run.kind") != kind_of.at(key))
        throw c.error(key, "'" + j.batch.case_file.string() + "' has run.kind = \"" +
                               pc.str("run.kind") + "\"; allowed: \"" + kind_of.at(key) + "\"");
      const Runner* r = registry().find(pc.str("run.kind"));
      if (r && r->validate) r->validate(pc);
    } catch (const CaseError& e) {
      throw c.error(key, "run " + j.batch.name + ": " + e.what());
    }
  }
}

double num(const nlohmann::json& s, const std::string& k) {
  return s.contains(k) && s[k].is_number() ? s[k].get<double>() : NAN;
}

void write_num(std::ostream& os, double v) {
  if (std::isfinite(v)) os << v;
}

const std::vector<std::string> kCols = {"U0_m_per_s",
                                        "vjet_over_U0",
                                        "vjet_preimpact_frame_over_U0",
                                        "vjet_window_s",
                                        "stress_wave_arrival_s",
                                        "apex_velocity_over_U0",
                                        "apex_velocity_tube_frame_over_U0",
                                        "impulse_ratio_meniscus_over_bottom",
                                        "dissipated_energy_fraction",
                                        "packing_fraction",
                                        "meniscus_contact_angle_deg",
                                        "cavitation_number",
                                        "vjet_over_U0_incompressible",
                                        "t_end_s",
                                        "fem_error_estimate"};

void run_comparison(RunContext& ctx) {
  const Case& c = ctx.cfg;
  const auto jobs = jobs_of(c, ctx.outdir);
  fs::create_directories(ctx.path("runs"));
  std::vector<BatchJob> bj;
  for (const auto& j : jobs) bj.push_back(j.batch);
  const int threads = c.integer("comparison.threads_per_run") > 0
                          ? static_cast<int>(c.integer("comparison.threads_per_run"))
                          : ctx.threads;
  ctx.log.info("comparison: " + std::to_string(jobs.size()) + " runs on " +
               std::to_string(par::size()) + " rank(s), " + std::to_string(threads) +
               " thread(s) each");
  // Phase 1: every run that prepares its own packing; phase 2: the runs at the other drop
  // heights that start from a phase-1 packing (when comparison.reuse_packing).
  BatchCounts n;
  std::vector<BatchResult> res(jobs.size());
  for (int phase = 1; phase <= 2; ++phase) {
    std::vector<BatchJob> part;
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const bool dependent = jobs[i].depends >= 0;
      if (dependent != (phase == 2)) continue;
      if (dependent && !res[static_cast<std::size_t>(jobs[i].depends)].ok()) {
        res[i].status =
            "failed (its prepared packing " + jobs[jobs[i].depends].batch.name + " failed)";
        ++n.failed;
        continue;
      }
      part.push_back(bj[i]);
      idx.push_back(i);
    }
    if (part.empty()) continue;
    BatchCounts pn;
    const auto pres = run_batch(part, threads, ctx, &pn);
    for (std::size_t k = 0; k < idx.size(); ++k) res[idx[k]] = pres[k];
    n.reused += pn.reused;
    n.ran += pn.ran;
    n.failed += pn.failed;
  }
  if (par::rank() != 0) return;  // rank 0 gathers and writes

  ScopedTimer t(ctx.timers, "gather");
  const double D_T = c.real("scene.tube_inner_diameter_m");
  atomic_write(ctx.path("comparison.csv"), [&](std::ostream& os) {
    os << "run,medium,fill_height_m,drop_height_m,particle_diameter_m,repeat,status,"
          "dem_n_particles,dem_tube_diameter_m,dem_fill_height_m,fill_height_equivalent_m";
    for (const auto& k : kCols) os << "," << k;
    os << "\n" << std::setprecision(10);
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const Job& j = jobs[i];
      const auto& s = res[i].summary;
      os << j.batch.name << "," << j.medium << "," << j.pt.fill_height_m << ","
         << j.pt.drop_height_m << ","
         << (j.medium.rfind("granular", 0) == 0 ? j.pt.particle_diameter_m : NAN) << "," << j.repeat
         << "," << (res[i].ok() ? "ok" : res[i].status) << ",";
      if (j.medium.rfind("granular", 0) == 0) {
        const double fill = num(s, "fill_height_m");
        os << num(s, "n_particles") << "," << j.dem.tube_diameter_m << ",";
        write_num(os, fill);
        os << ",";
        write_num(os, fill * D_T / j.dem.tube_diameter_m);
      } else {
        os << ",,," << j.pt.fill_height_m;
      }
      for (const auto& k : kCols) {
        os << ",";
        write_num(os, num(s, k));
      }
      os << "\n";
    }
  });
  // Run times apart from the physics, so the physics tables of a resumed study are identical.
  atomic_write(ctx.path("comparison_timing.csv"), [&](std::ostream& os) {
    os << "run,medium,status,wall_time_s,threads\n" << std::setprecision(6);
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      os << jobs[i].batch.name << "," << jobs[i].medium << "," << res[i].status << ",";
      write_num(os, num(res[i].summary, "wall_time_s"));
      os << ",";
      write_num(os, num(res[i].summary, "threads"));
      os << "\n";
    }
  });
  // Mean and sample standard deviation over the repeats of every (medium, L_G, H, d).
  struct Acc {
    int n = 0;
    std::map<std::string, std::vector<double>> v;
  };
  std::map<std::tuple<std::string, double, double, double>, Acc> groups;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!res[i].ok()) continue;
    const Job& j = jobs[i];
    auto& g = groups[{j.medium, j.pt.fill_height_m, j.pt.drop_height_m,
                      j.medium.rfind("granular", 0) == 0 ? j.pt.particle_diameter_m : 0.0}];
    ++g.n;
    for (const auto& k : kCols)
      if (std::isfinite(num(res[i].summary, k))) g.v[k].push_back(num(res[i].summary, k));
  }
  atomic_write(ctx.path("comparison_stats.csv"), [&](std::ostream& os) {
    os << "medium,fill_height_m,drop_height_m,particle_diameter_m,n_ok";
    for (const auto& k : kCols) os << "," << k << "_mean," << k << "_std";
    os << "\n" << std::setprecision(10);
    for (const auto& [key, g] : groups) {
      const auto& [m, L, H, d] = key;
      os << m << "," << L << "," << H << ",";
      if (m.rfind("granular", 0) == 0) os << d;
      os << "," << g.n;
      for (const auto& k : kCols) {
        os << ",";
        auto it = g.v.find(k);
        if (it == g.v.end() || it->second.empty()) {
          os << ",";
          continue;
        }
        const auto& x = it->second;
        double mean = 0;
        for (double v : x) mean += v;
        mean /= static_cast<double>(x.size());
        double var = 0;
        for (double v : x) var += (v - mean) * (v - mean);
        var = x.size() > 1 ? var / static_cast<double>(x.size() - 1) : 0.0;
        os << mean << "," << std::sqrt(var);
      }
      os << "\n";
    }
  });

  // The field comparison (Fig. 5): for every L_G, the pressure impulse against the
  // coarse-grained DEM snapshot nearest comparison.field_time_s after the stop (first H, first
  // d, repeat 0).
  bool first = true;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (jobs[i].medium != "field" || !res[i].ok()) continue;
    std::size_t g = jobs.size();
    for (std::size_t k = 0; k < jobs.size(); ++k)
      if (jobs[k].medium == "granular" && jobs[k].repeat == 0 && res[k].ok() &&
          jobs[k].pt.fill_height_m == jobs[i].pt.fill_height_m &&
          jobs[k].pt.drop_height_m == c.reals("comparison.drop_heights_m").front() &&
          jobs[k].pt.particle_diameter_m == c.reals("comparison.particle_diameters_m").front()) {
        g = k;
        break;
      }
    if (g == jobs.size()) continue;
    // the snapshot nearest the requested time
    fs::path best;
    double best_t = NAN, best_err = 1e300;
    for (const auto& e : fs::directory_iterator(jobs[g].batch.dir)) {
      const std::string nm = e.path().filename().string();
      if (nm.rfind("grains_", 0) != 0 || e.path().extension() != ".h5") continue;
      double ts = 0;
      try {
        ts = analysis::h5_attribute(e.path(), "time_s");
      } catch (const std::exception&) {
        continue;
      }
      if (std::abs(ts - c.real("comparison.field_time_s")) < best_err) {
        best_err = std::abs(ts - c.real("comparison.field_time_s"));
        best = e.path();
        best_t = ts;
      }
    }
    if (best.empty()) {
      ctx.log.warn("field comparison: no grain snapshot in " + jobs[g].batch.dir.string());
      continue;
    }
    const auto liq = analysis::read_impulse_field(jobs[i].batch.dir / "fields.h5");
    const auto grains = analysis::read_grain_snapshot(best);
    analysis::FieldCompareParams p;
    p.liquid_radius_m = 0.5 * D_T;
    p.liquid_fill_m = jobs[i].pt.fill_height_m;
    p.dem_radius_m = 0.5 * jobs[g].dem.tube_diameter_m;
    p.dem_fill_m = num(res[g].summary, "fill_height_m");
    p.U0_m_per_s = liq.U0_m_per_s;
    p.kernel_width_m = c.real("comparison.field_kernel_width_d") * jobs[g].pt.particle_diameter_m;
    p.band_over_R = c.real("comparison.field_band_over_R");
    if (!std::isfinite(p.dem_fill_m)) continue;
    const auto fc = analysis::compare_impulse_with_dem(liq, grains, p);
    const std::string name = "field_comparison_LG" + mm(jobs[i].pt.fill_height_m) + ".csv";
    atomic_write(ctx.path(name), [&](std::ostream& os) {
      os << "# pressure impulse (" << jobs[i].batch.name << ") against coarse-grained DEM ("
         << best.string() << ", t = " << best_t << " s after the stop, kernel width "
         << p.kernel_width_m << " m), pre-impact frame, / U0; correlation of v_r "
         << fc.cmp.correlation_r << ", of v_z " << fc.cmp.correlation_z << " (stacked "
         << fc.cmp.correlation << ")"
         << ", relative L2 " << fc.cmp.relative_l2 << " over " << fc.cmp.n_points << " points\n"
         << "xi_r_over_R,zeta_depth_over_R,liquid_vr_over_U0,liquid_vz_over_U0,dem_vr_over_U0,"
            "dem_vz_over_U0,in_band\n"
         << std::setprecision(8);
      for (const auto& row : fc.rows) {
        os << row.xi << "," << row.zeta << ",";
        write_num(os, row.liq_r);
        os << ",";
        write_num(os, row.liq_z);
        os << ",";
        write_num(os, row.dem_r);
        os << ",";
        write_num(os, row.dem_z);
        os << "," << (row.in_band ? 1 : 0) << "\n";
      }
    });
    ctx.log.info("field comparison L_G = " + std::to_string(jobs[i].pt.fill_height_m) +
                 " m: correlation of v_r " + std::to_string(fc.cmp.correlation_r) + ", of v_z " +
                 std::to_string(fc.cmp.correlation_z) + ", relative L2 " +
                 std::to_string(fc.cmp.relative_l2) + " over " + std::to_string(fc.cmp.n_points) +
                 " points -> " + name);
    if (first) {
      // field_correlation: the mean of the per-component correlations (see
      // analysis::FieldComparison: the stacked one is dominated by the mean upward flow).
      ctx.summary.set("field_correlation", 0.5 * (fc.cmp.correlation_r + fc.cmp.correlation_z));
      ctx.summary.set("field_correlation_vr", fc.cmp.correlation_r);
      ctx.summary.set("field_correlation_vz", fc.cmp.correlation_z);
      ctx.summary.set("field_correlation_stacked", fc.cmp.correlation);
      ctx.summary.set("field_relative_l2", fc.cmp.relative_l2);
      ctx.summary.set("field_points", fc.cmp.n_points);
      ctx.summary.set("field_fill_height_m", jobs[i].pt.fill_height_m);
      ctx.summary.set("field_dem_time_s", best_t);
      first = false;
    }
  }
  for (const char* m : kMedia) {
    double sum = 0;
    int k = 0;
    for (std::size_t i = 0; i < jobs.size(); ++i)
      if (jobs[i].medium == m && res[i].ok() &&
          std::isfinite(num(res[i].summary, "vjet_over_U0"))) {
        sum += num(res[i].summary, "vjet_over_U0");
        ++k;
      }
    if (k) ctx.summary.set(std::string(m) + "_vjet_over_U0_mean", sum / k);
  }
  ctx.summary.set("comparison_runs_total", jobs.size());
  ctx.summary.set("comparison_runs_reused", n.reused);
  ctx.summary.set("comparison_runs_run", n.ran);
  ctx.summary.set("comparison_runs_failed", n.failed);
  ctx.log.info("comparison: " + std::to_string(jobs.size()) + " runs (" + std::to_string(n.reused) +
               " reused, " + std::to_string(n.ran) + " run, " + std::to_string(n.failed) +
               " failed) -> " + ctx.path("comparison.csv").string());
  if (n.failed)
    throw RunRefused(std::to_string(n.failed) + " comparison runs failed; rerun to retry them");
}

}  // namespace

std::vector<BatchJob> contact_angle_jobs(const Case& c, const fs::path& outdir,
                                         const std::vector<double>& angles_deg) {
  std::vector<BatchJob> out;
  const fs::path liq = case_path(c, "comparison.liquid_case");
  if (liq.empty()) return out;
  coupling::ScenePoint p;
  p.tube_inner_diameter_m = c.real("scene.tube_inner_diameter_m");
  p.rebound_velocity_m_per_s = c.real("scene.rebound_velocity_m_per_s");
  const auto fills = c.reals("comparison.fill_heights_m");
  p.fill_height_m = fills[fills.size() / 2];
  p.drop_height_m = c.reals("comparison.drop_heights_m").front();
  for (double th : angles_deg) {
    std::ostringstream nm, v;
    nm << "theta" << th << "_LG" << mm(p.fill_height_m) << "_H" << mm(p.drop_height_m);
    v << std::setprecision(12) << th;
    BatchJob j{nm.str(), liq, coupling::liquid_sets(p), outdir / nm.str()};
    for (const auto& st : extra_sets(c, "liquid")) j.sets.push_back(st);
    j.sets.push_back("liquid.contact_angle_deg=" + v.str());
    out.push_back(j);
  }
  return out;
}

std::pair<double, double> estimate_comparison_seconds(const Case& c, double particle_steps_per_s,
                                                      double liquid_run_s, int threads) {
  double lo = 0, hi = 0;
  for (const auto& j : jobs_of(c, "/nonexistent", true)) {
    const Case pc = load_case(j.batch.case_file, j.batch.sets, *c.schema);
    if (j.medium.rfind("granular", 0) != 0) {  // scaled by the simulated time of a jet run
      const double f = j.medium == "field" ? 1.0 : pc.real("jet.measurement_time_s") / 10e-3;
      lo += liquid_run_s * f;
      hi += liquid_run_s * f;
      continue;
    }
    const double E = pc.real("granular.youngs_modulus_Pa"), nu = pc.real("granular.poisson_ratio");
    const double rho = pc.real("granular.density_kg_per_m3");
    const double G = E / (2 * (1 + nu));
    const double r = 0.5 * pc.real("granular.particle_diameter_m");
    const double t_rayleigh = std::numbers::pi * r * std::sqrt(rho / G) / (0.1631 * nu + 0.8766);
    const double dt = pc.real("granular_jet.dt_rayleigh_fraction") * t_rayleigh;
    const double t_meas = pc.real("granular_jet.measurement_time_s");
    const double t_lo =
        (pc.str("granular_jet.packing_file").empty() ? pc.real("granular_jet.settle_min_time_s")
                                                     : 0.0) +
        pc.real("granular_jet.relax_min_time_s") + t_meas;
    const double t_hi = (pc.str("granular_jet.packing_file").empty()
                             ? std::max(pc.real("granular_jet.settle_min_time_s"),
                                        pc.real("granular_jet.settle_max_time_s"))
                             : 0.0) +
                        std::max(pc.real("granular_jet.relax_min_time_s"),
                                 pc.real("granular_jet.relax_max_time_s")) +
                        t_meas;
    const double per =
        static_cast<double>(j.dem.n_particles) / dt / particle_steps_per_s / std::max(1, threads);
    lo += per * (j.depends >= 0 ? t_meas : t_lo);  // a reused packing runs only the impact
    hi += per * (j.depends >= 0 ? t_meas : t_hi);
  }
  return {lo, hi};
}

void register_comparison(Registry& r) {
  Schema& s = r.schema();
  s.reals("comparison.fill_heights_m", std::vector<double>{0.025, 0.040, 0.060}, Range::positive(),
          0, "L_G values, measured at the wall in the real tube [m]");
  s.reals("comparison.drop_heights_m", std::vector<double>{0.030}, Range::nonnegative(), 0,
          "H values [m]; U0 = sqrt(2 g H) + scene.rebound_velocity_m_per_s");
  s.reals("comparison.liquid_drop_heights_m", std::vector<double>{}, Range::nonnegative(), 0,
          "the drop heights (among comparison.drop_heights_m) of the liquid runs [m]; empty: all");
  s.reals("comparison.particle_diameters_m", std::vector<double>{45e-6}, Range::positive(), 0,
          "grain diameters d of the DEM runs [m] (paper: 45 and 70 um)");
  s.integer("comparison.repeats", 1, Range::closed(1, 100),
            "DEM repeats per point on different random packings (paper: 5)");
  s.integer("comparison.seed0", 1, Range::closed(0, 9.0e18), "granular.seed of repeat 0");
  s.string("comparison.liquid_case", "", {},
           "base liquid.jet case (relative to this file or the working dir; empty: none)");
  s.string("comparison.field_case", "", {},
           "base liquid.pressure_impulse case for the velocity field after the stop (empty: none)");
  s.string("comparison.granular_case", "", {}, "base granular.jet case (empty: none)");
  s.string(
      "comparison.liquid_cavitation_case", "", {},
      "base liquid.jet case with jet.bottom_forcing = \"cavitation\" (cases/liquid/"
      "jet_cavitation.toml), run at every liquid point beside the impulsive one (empty: none)");
  s.reals("comparison.sequence_fill_heights_m", std::vector<double>{}, Range::positive(), 0,
          "L_G of the image sequences of Figs. 2 and 4 (paper: 25 and 100 mm) [m]; empty: none");
  s.reals("comparison.sequence_drop_heights_m", std::vector<double>{}, Range::nonnegative(), 0,
          "H of the image sequences (paper: 30 and 110 mm) [m]");
  s.reals("comparison.sequence_times_s",
          std::vector<double>{-3e-3, 0.0, 3e-3, 9e-3, 15e-3, 21e-3, 27e-3}, Range::closed(-1, 1), 0,
          "frame times of the sequences after the stop (paper: -3, 0, 3, 9, 15, 21, 27 ms; "
          "before the stop: the prepared state at rest in the falling tube) [s]");
  s.real("comparison.sequence_liquid_end_time_s", 0.0, Range::closed(-1, 1),
         "end of the liquid sequence runs [s]: 0 = the last sequence time, < 0 = no liquid "
         "sequences; frames after it are marked as beyond the run");
  s.real("comparison.sequence_granular_end_time_s", 0.0, Range::closed(-1, 1),
         "end of the granular sequence runs [s]: 0 = the last sequence time, < 0 = no granular "
         "sequences; frames after it are marked as beyond the run");
  s.real("comparison.dem_tube_diameter_grains", 20.0, Range::closed(4, 400),
         "DEM tube diameter D_dem in grain diameters (paper and anchor scene: 20) [-]");
  s.real("comparison.dem_packing_fraction", 0.574, Range::open(0.3, 0.74),
         "packing fraction that turns the scaled L_G into a grain count N [-]");
  s.integer("comparison.dem_max_particles", 100000, Range::closed(50, 1e8),
            "largest N a point may map to (refused above) [-]");
  s.real("comparison.field_time_s", 2e-4, Range::positive(),
         "time after the stop of the DEM snapshot compared with the pressure impulse [s]");
  s.real("comparison.field_kernel_width_d", 1.5, Range::closed(0.5, 5),
         "coarse-graining Gaussian width in grain diameters [-]");
  s.real("comparison.field_band_over_R", 1.0, Range::positive(),
         "field comparison: depth band below the liquid's free surface [tube radii]");
  s.boolean("comparison.reuse_packing", true,
            "DEM: prepare one packing (settle, meniscus, relax) per L_G, d and repeat at the first "
            "drop height and start the other drop heights from its stage checkpoint (the impact "
            "is the only stage that depends on H)");
  s.boolean("comparison.flat_reference", true,
            "DEM: also run the first point with a flat surface (granular.meniscus = flat) from "
            "its settled packing (the paper: a flat surface gives no jet)");
  s.integer("comparison.threads_per_run", 0, Range::closed(0, 4096),
            "OpenMP threads of each run (0 = the study's --threads)");
  auto set = std::make_shared<Schema>(true);
  set->string("medium", std::nullopt, {"liquid", "liquid_cavitation", "field", "granular"},
              "which base case");
  set->string("key", std::nullopt, {}, "case key of that base case");
  set->string("value", std::nullopt, {}, "its value, as on the command line of --set");
  s.table_array("comparison.set", set,
                "[[comparison.set]] medium = ..., key = ..., value = ...: extra overrides");
  Runner run;
  run.kind = "comparison";
  run.doc =
      "one scene, both media: liquid jet, pressure-impulse field and granular jet side by "
      "side (resumable; MPI distributes the runs)";
  run.validate = validate_comparison;
  run.physics = [](const Case& c) {
    std::vector<PhysicsItem> items;
    items.push_back({"liquid jet (" + c.str("comparison.liquid_case") + ")",
                     !c.str("comparison.liquid_case").empty(), "see its own `focusjet check`"});
    items.push_back(
        {"liquid jet with cavitation (" + c.str("comparison.liquid_cavitation_case") + ")",
         !c.str("comparison.liquid_cavitation_case").empty(),
         "issue 5: the cavitating bottom history as a piston"});
    items.push_back({"image sequences (Figs. 2 and 4)",
                     !c.reals("comparison.sequence_fill_heights_m").empty() &&
                         !c.reals("comparison.sequence_drop_heights_m").empty(),
                     "comparison.sequence_*"});
    items.push_back({"pressure-impulse field (" + c.str("comparison.field_case") + ")",
                     !c.str("comparison.field_case").empty(), "Fig. 5 comparison"});
    items.push_back({"granular jet (" + c.str("comparison.granular_case") + ")",
                     !c.str("comparison.granular_case").empty(),
                     "scaled tube of comparison.dem_tube_diameter_grains grains"});
    return items;
  };
  run.run = run_comparison;
  r.add(std::move(run));
}

}  // namespace fj
