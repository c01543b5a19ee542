// focusjet coupling: the comparison study's pipeline (see study.hpp).
#include "coupling/study.hpp"
#include "common/format.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "analysis/field_compare.hpp"
#include "analysis/h5read.hpp"
#include "common/parallel.hpp"
#include "common/scene.hpp"
#include "common/stats.hpp"
#include "granular/protocol/jet.hpp"

namespace fj::coupling {

const char* medium_name(Medium m) {
  switch (m) {
    case Medium::liquid:
      return "liquid";
    case Medium::liquid_cavitation:
      return "liquid_cavitation";
    case Medium::field:
      return "field";
    case Medium::granular:
      return "granular";
    case Medium::granular_flat:
      return "granular_flat";
    case Medium::granular_gas:
      return "granular_gas";
    case Medium::liquid_sequence:
      return "liquid_sequence";
    case Medium::granular_sequence:
      return "granular_sequence";
  }
  return "?";
}

bool is_granular(Medium m) {
  return m == Medium::granular || m == Medium::granular_flat || m == Medium::granular_gas ||
         m == Medium::granular_sequence;
}

const char* base_case_key(Medium m) {
  switch (m) {
    case Medium::liquid_cavitation:
      return "comparison.liquid_cavitation_case";
    case Medium::field:
      return "comparison.field_case";
    case Medium::liquid:
    case Medium::liquid_sequence:
      return "comparison.liquid_case";
    default:
      return "comparison.granular_case";
  }
}

const char* base_case_kind(Medium m) {
  return m == Medium::field ? "liquid.pressure_impulse"
         : is_granular(m)   ? "granular.jet"
                            : "liquid.jet";
}

namespace {

/// A base case path: relative to the study's case file when the file exists there, otherwise as
/// given (relative to the working directory).
fs::path case_path(const Case& c, const std::string& key) {
  fs::path p = c.str(key);
  if (p.empty()) return p;
  if (p.is_relative()) {
    const fs::path beside = c.file.parent_path() / p;
    if (fs::exists(beside)) return beside;
  }
  return p;
}

/// A length in the unit `scale` (1e3: mm, 1e6: um) for a run name: "25", "0p5".
std::string name_number(double v, double scale) {
  std::string s = format_number(v * scale, 6);
  std::replace(s.begin(), s.end(), '.', 'p');
  return s;
}
std::string mm(double v_m) {
  return name_number(v_m, 1e3);
}
std::string um(double v_m) {
  return name_number(v_m, 1e6);
}

/// The [[comparison.set]] overrides of one medium.
Overrides extra_overrides(const Case& c, Medium m) {
  Overrides o;
  for (const auto& r : c.records("comparison.set"))
    if (r.str("medium") == medium_name(m)) o.push_back({r.str("key"), r.str("value")});
  return o;
}

/// Sets `o` in `to`: replaces an override of the same key (a later one is the more specific:
/// the point's scene, then [[comparison.set]], then what the study's step needs), or appends.
void put(Overrides& to, const Override& o) {
  for (auto& x : to)
    if (x.key == o.key) {
      x.value = o.value;
      return;
    }
  to.push_back(o);
}

void append(Overrides& to, const Overrides& from) {
  for (const auto& o : from) put(to, o);
}

/// The checkpoint of `stage` in a granular jet run directory.
fs::path stage_checkpoint(const fs::path& run_dir, const std::string& stage) {
  return granular::protocol::stage_checkpoint(run_dir, stage);
}

/// The stage whose checkpoint holds the prepared bed at rest before the stop (the last stage
/// before the impact).
std::string prepared_stage() {
  const auto& names = granular::protocol::JetProtocol::stage_names();
  return names[names.size() - 2];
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

/// Builds the jobs of a study: the scene points, then the flat reference, then the sequences.
class StudyPlanner {
 public:
  StudyPlanner(const Case& c, const fs::path& outdir, bool for_validation)
      : c_(c),
        absdir_(fs::absolute(outdir).lexically_normal()),
        for_validation_(for_validation),
        scene_(scene_from(c)),
        drops_(c.reals("comparison.drop_heights_m")),
        diams_(c.reals("comparison.particle_diameters_m")) {
    liquid_drops_ = c.reals("comparison.liquid_drop_heights_m");
    if (liquid_drops_.empty()) liquid_drops_ = drops_;
    cavitation_drops_ = c.reals("comparison.cavitation_drop_heights_m");
    if (cavitation_drops_.empty()) cavitation_drops_ = liquid_drops_;
    reuse_ = c.boolean("comparison.reuse_packing");
    granular_fills_ = c.reals("comparison.granular_fill_heights_m");
  }

  std::vector<StudyJob> plan() {
    for (double L : c_.reals("comparison.fill_heights_m")) plan_fill_height(L);
    if (c_.boolean("comparison.gas_reference")) plan_gas_reference();
    if (c_.boolean("comparison.flat_reference")) plan_flat_reference();
    for (double L : c_.reals("comparison.sequence_fill_heights_m"))
      for (double H : c_.reals("comparison.sequence_drop_heights_m")) plan_sequences(L, H);
    for (auto& j : jobs_) j.dir = absdir_ / "runs" / j.name;
    return std::move(jobs_);
  }

 private:
  ScenePoint point(double L, double H, double d) const {
    ScenePoint p;
    p.tube_inner_diameter_m = scene_.tube_inner_diameter_m;
    p.fill_height_m = L;
    p.drop_height_m = H;
    p.rebound_velocity_m_per_s = scene_.rebound_velocity_m_per_s;
    p.particle_diameter_m = d;
    return p;
  }

  bool has(Medium m) const { return !c_.str(base_case_key(m)).empty(); }

  StudyJob liquid_job(Medium m, const ScenePoint& p, const std::string& name) const {
    StudyJob j;
    j.medium = m;
    j.pt = p;
    j.name = name;
    j.case_file = case_path(c_, base_case_key(m));
    j.overrides = liquid_sets(p);
    return j;
  }

  StudyJob granular_job(Medium m, const ScenePoint& p, int repeat) const {
    StudyJob j;
    j.medium = m;
    j.pt = p;
    j.repeat = repeat;
    j.dem = map_to_dem(p, c_.real("comparison.dem_tube_diameter_grains"),
                       c_.real("comparison.dem_packing_fraction"));
    j.case_file = case_path(c_, base_case_key(m));
    j.overrides = granular_sets(p, j.dem, c_.integer("comparison.seed0") + repeat);
    return j;
  }

  /// Makes `j` start from the `stage` checkpoint of job `k`.
  void start_from(StudyJob& j, long k, const std::string& stage) const {
    j.depends = k;
    j.start_stage = stage;
    if (!for_validation_)
      put(j.overrides,
          {"granular_jet.from_checkpoint",
           stage_checkpoint(absdir_ / "runs" / jobs_[static_cast<std::size_t>(k)].name, stage)
               .string()});
  }

  static bool contains(const std::vector<double>& v, double x) {
    return std::find(v.begin(), v.end(), x) != v.end();
  }

  void plan_fill_height(double L) {
    if (has(Medium::field)) {  // the field right after the stop does not depend on H (~ U0)
      StudyJob j =
          liquid_job(Medium::field, point(L, drops_.front(), diams_.front()), "field_LG" + mm(L));
      append(j.overrides, extra_overrides(c_, Medium::field));
      jobs_.push_back(j);
    }
    for (double H : drops_) {
      plan_liquid_point(L, H);
      if (has(Medium::granular) && (granular_fills_.empty() || contains(granular_fills_, L)))
        for (double d : diams_)
          for (int r = 0; r < c_.integer("comparison.repeats"); ++r)
            plan_granular_point(L, H, d, r);
    }
  }

  /// The impulsive liquid run at (L, H), and the cavitating one: at a cavitation drop height the
  /// cavitating run carries its own impulsive twin (jet.compare_with_impulse), which then serves
  /// as the impulsive run of that point unless H is also a liquid drop height.
  void plan_liquid_point(double L, double H) {
    const auto p = point(L, H, diams_.front());
    const std::string at = "_LG" + mm(L) + "_H" + mm(H);
    Overrides liquid_extra = extra_overrides(c_, Medium::liquid);
    if (has(Medium::liquid) && contains(liquid_drops_, H)) {
      StudyJob j = liquid_job(Medium::liquid, p, "liquid" + at);
      append(j.overrides, liquid_extra);
      jobs_.push_back(j);
    }
    if (has(Medium::liquid_cavitation) && contains(cavitation_drops_, H)) {
      StudyJob j = liquid_job(Medium::liquid_cavitation, p, "liquid_cavitation" + at);
      append(j.overrides, liquid_extra);  // the same jet numerics, then its own
      put(j.overrides, {"jet.compare_with_impulse",
                        contains(liquid_drops_, H) && has(Medium::liquid) ? "false" : "true"});
      append(j.overrides, extra_overrides(c_, Medium::liquid_cavitation));
      jobs_.push_back(j);
    }
  }

  void plan_granular_point(double L, double H, double d, int r) {
    StudyJob j = granular_job(Medium::granular, point(L, H, d), r);
    std::ostringstream nm;
    nm << "granular_LG" << mm(L) << "_H" << mm(H) << "_d" << um(d) << "_r" << std::setw(2)
       << std::setfill('0') << r;
    j.name = nm.str();
    const auto key = std::make_tuple(L, d, r);
    if (H == drops_.front() || !reuse_)
      first_of_[key] = static_cast<long>(jobs_.size());
    else
      start_from(j, first_of_.at(key), prepared_stage());
    if (r == 0 && H == drops_.front() && has(Medium::field))
      put(j.overrides, {"granular_jet.snapshot_interval_s",
                        format_number(c_.real("comparison.field_time_s"), 12)});
    append(j.overrides, extra_overrides(c_, Medium::granular));
    jobs_.push_back(j);
  }

  /// The same beds with the pore gas (granular.gas = "darcy", the scaled tube's viscosity,
  /// docs/gas.md): every curved granular run again, from the prepared packing of its curved twin,
  /// so that the gas is the only difference. The bed is at rest before the stop, so the gas
  /// starts there in equilibrium at p0; [[comparison.set]] medium = "granular_gas" adds to it.
  void plan_gas_reference() {
    const std::size_t n = jobs_.size();
    std::ostringstream fractions;
    for (double f : c_.reals("comparison.gas_field_window_fractions"))
      fractions << (fractions.tellp() > 0 ? "," : "") << format_number(f, 12);
    for (std::size_t k = 0; k < n; ++k) {
      const StudyJob& twin = jobs_[k];
      if (twin.medium != Medium::granular) continue;
      StudyJob j = twin;
      j.medium = Medium::granular_gas;
      j.name = "granular_gas" + twin.name.substr(std::string("granular").size());
      std::erase_if(j.overrides, [](const Override& o) {
        return o.key == "granular_jet.snapshot_interval_s" ||
               o.key == "granular_jet.from_checkpoint";
      });
      put(j.overrides, {"granular.gas", "darcy"});
      put(j.overrides, {"granular.gas_viscosity_scale", "tube_ratio"});
      put(j.overrides,
          {"granular.gas_real_tube_diameter_m", format_number(twin.pt.tube_inner_diameter_m, 12)});
      put(j.overrides, {"granular_jet.gas_field_window_fractions", "[" + fractions.str() + "]"});
      append(j.overrides, extra_overrides(c_, Medium::granular_gas));
      if (reuse_)
        start_from(j, twin.depends >= 0 ? twin.depends : static_cast<long>(k), prepared_stage());
      jobs_.push_back(j);
    }
  }

  /// The flat-surface reference (a flat granular surface gives no jet): every seed of the first
  /// drop height at each fill height of comparison.flat_fill_heights_m (empty: the first L_G),
  /// with granular.meniscus = "flat", from the settled packing of its curved twin.
  void plan_flat_reference() {
    auto fills = c_.reals("comparison.flat_fill_heights_m");
    if (fills.empty() && !c_.reals("comparison.fill_heights_m").empty())
      fills = {c_.reals("comparison.fill_heights_m").front()};
    const std::size_t n = jobs_.size();
    for (std::size_t k = 0; k < n; ++k) {
      const StudyJob& twin = jobs_[k];
      if (twin.medium != Medium::granular || twin.depends >= 0 ||
          !contains(fills, twin.pt.fill_height_m))
        continue;
      StudyJob j = twin;
      j.medium = Medium::granular_flat;
      j.name = "granular_flat" + twin.name.substr(std::string("granular").size());
      std::erase_if(j.overrides,
                    [](const Override& o) { return o.key == "granular_jet.snapshot_interval_s"; });
      put(j.overrides, {"granular.meniscus", "flat"});
      start_from(j, static_cast<long>(k), granular::protocol::JetProtocol::stage_names().front());
      jobs_.push_back(j);
    }
  }

  /// The image sequences of the paper's Figs. 2 and 4 (comparison.sequence_*): one liquid and one
  /// granular run per (L_G, H), carried to the last frame time and writing frames at a cadence
  /// that hits the requested times. A granular sequence run starts from the prepared packing of
  /// the study's run at the same L_G when there is one.
  void plan_sequences(double L, double H) {
    const double liq_end = sequence_end_s(c_, "comparison.sequence_liquid_end_time_s");
    const double gra_end = sequence_end_s(c_, "comparison.sequence_granular_end_time_s");
    const double d = diams_.front();
    if (has(Medium::liquid) && liq_end > 0) {
      StudyJob j = liquid_job(Medium::liquid_sequence, point(L, H, d),
                              "liquid_sequence_LG" + mm(L) + "_H" + mm(H));
      append(j.overrides, extra_overrides(c_, Medium::liquid));
      put(j.overrides, {"jet.measurement_time_s", format_number(liq_end, 12)});
      put(j.overrides,
          {"jet.output_interval_s", format_number(sequence_interval_s(c_, liq_end, 1e-3), 12)});
      jobs_.push_back(j);
    }
    if (has(Medium::granular) && gra_end > 0) {
      StudyJob j = granular_job(Medium::granular_sequence, point(L, H, d), 0);
      j.name = "granular_sequence_LG" + mm(L) + "_H" + mm(H) + "_d" + um(d);
      append(j.overrides, extra_overrides(c_, Medium::granular));
      for (const std::string k : {"measurement_time_s", "vjet_window_s"})
        put(j.overrides, {"granular_jet." + k, format_number(gra_end, 12)});
      put(j.overrides, {"granular_jet.vjet_window_start_s", "0"});
      put(j.overrides, {"granular_jet.slice_times_s", "[]"});
      put(j.overrides, {"granular_jet.snapshot_interval_s",
                        format_number(sequence_interval_s(c_, gra_end, gra_end), 12)});
      const auto it = first_of_.find(std::make_tuple(L, d, 0));
      if (reuse_ && it != first_of_.end()) start_from(j, it->second, prepared_stage());
      jobs_.push_back(j);
    }
  }

  const Case& c_;
  fs::path absdir_;
  bool for_validation_;
  Scene scene_;
  std::vector<double> drops_, diams_, liquid_drops_, cavitation_drops_, granular_fills_;
  bool reuse_ = true;
  std::vector<StudyJob> jobs_;
  std::map<std::tuple<double, double, int>, long> first_of_;  ///< (L, d, seed) -> preparing job
};

BatchJob batch_job(const StudyJob& j) {
  return {j.name, j.case_file, to_set_arguments(j.overrides), j.dir};
}

double num(const nlohmann::json& s, const std::string& k) {
  return s.contains(k) && s[k].is_number() ? s[k].get<double>() : NAN;
}

void write_num(std::ostream& os, double v) {
  if (std::isfinite(v)) os << v;
}

/// The summary keys of every run that comparison.csv and comparison_stats.csv carry.
const std::vector<std::string> kCols = {"U0_m_per_s",
                                        "vjet_over_U0",
                                        "vjet_over_U0_matched",
                                        "matched_window_s",
                                        "matched_window_reached_s",
                                        "vjet_preimpact_frame_over_U0",
                                        "vjet_window_s",
                                        "stress_wave_arrival_s",
                                        "apex_velocity_over_U0",
                                        "apex_velocity_tube_frame_over_U0",
                                        "impulse_ratio_meniscus_over_bottom",
                                        "dissipated_energy_fraction",
                                        "gas_energy_taken_fraction",
                                        "prestop_rms_speed_over_U0",
                                        "packing_fraction",
                                        "meniscus_contact_angle_deg",
                                        "cavitation_number",
                                        "forcing_impact_duration_s",
                                        "vjet_over_U0_incompressible",
                                        "vjet_over_U0_incompressible_same_window",
                                        "dt_over_rayleigh_time",
                                        "t_end_s",
                                        "fem_error_estimate"};

void write_comparison_csv(const Case& c, const std::vector<StudyJob>& jobs,
                          const std::vector<BatchResult>& res, RunContext& ctx) {
  const double D_T = c.real("scene.tube_inner_diameter_m");
  atomic_write(ctx.path("comparison.csv"), [&](std::ostream& os) {
    os << "run,medium,fill_height_m,drop_height_m,particle_diameter_m,repeat,status,"
          "dem_n_particles,dem_tube_diameter_m,dem_fill_height_m,fill_height_equivalent_m";
    for (const auto& k : kCols) os << "," << k;
    os << "\n" << std::setprecision(10);
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const StudyJob& j = jobs[i];
      const auto& s = res[i].summary;
      const bool dem = is_granular(j.medium);
      os << j.name << "," << medium_name(j.medium) << "," << j.pt.fill_height_m << ","
         << j.pt.drop_height_m << "," << (dem ? j.pt.particle_diameter_m : NAN) << "," << j.repeat
         << "," << (res[i].ok() ? "ok" : res[i].status) << ",";
      if (dem) {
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
}

/// Run times apart from the physics, so the physics tables of a resumed study are identical.
void write_timing_csv(const std::vector<StudyJob>& jobs, const std::vector<BatchResult>& res,
                      RunContext& ctx) {
  atomic_write(ctx.path("comparison_timing.csv"), [&](std::ostream& os) {
    os << "run,medium,status,wall_time_s,threads\n" << std::setprecision(6);
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      os << jobs[i].name << "," << medium_name(jobs[i].medium) << "," << res[i].status << ",";
      write_num(os, num(res[i].summary, "wall_time_s"));
      os << ",";
      write_num(os, num(res[i].summary, "threads"));
      os << "\n";
    }
  });
}

/// Mean, sample standard deviation and standard error over the seeds of every
/// (medium, L_G, H, d).
void write_stats_csv(const std::vector<StudyJob>& jobs, const std::vector<BatchResult>& res,
                     RunContext& ctx) {
  struct Group {
    std::size_t n = 0;
    std::map<std::string, std::vector<double>> v;
  };
  std::map<std::tuple<Medium, double, double, double>, Group> groups;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!res[i].ok()) continue;
    const StudyJob& j = jobs[i];
    auto& g = groups[{j.medium, j.pt.fill_height_m, j.pt.drop_height_m,
                      is_granular(j.medium) ? j.pt.particle_diameter_m : 0.0}];
    ++g.n;
    for (const auto& k : kCols)
      if (std::isfinite(num(res[i].summary, k))) g.v[k].push_back(num(res[i].summary, k));
  }
  atomic_write(ctx.path("comparison_stats.csv"), [&](std::ostream& os) {
    os << "medium,fill_height_m,drop_height_m,particle_diameter_m,n_ok";
    for (const auto& k : kCols) os << "," << k << "_mean," << k << "_std," << k << "_n";
    os << "\n" << std::setprecision(10);
    for (const auto& [key, g] : groups) {
      const auto& [m, L, H, d] = key;
      os << medium_name(m) << "," << L << "," << H << ",";
      if (is_granular(m)) os << d;
      os << "," << g.n;
      for (const auto& k : kCols) {
        const auto it = g.v.find(k);
        const SampleStats st = sample_stats(it == g.v.end() ? std::vector<double>{} : it->second);
        os << ",";
        write_num(os, st.mean);
        os << ",";
        write_num(os, st.std);
        os << "," << st.n;
      }
      os << "\n";
    }
  });
}

/// The grain snapshot of a run directory nearest `t_s` after the stop, and its time.
std::pair<fs::path, double> nearest_snapshot(const fs::path& dir, double t_s) {
  fs::path best;
  double best_t = NAN, best_err = 1e300;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string nm = e.path().filename().string();
    if (nm.rfind("grains_", 0) != 0 || e.path().extension() != ".h5") continue;
    double ts = 0;
    try {
      ts = analysis::h5_attribute(e.path(), "time_s");
    } catch (const std::exception&) {
      continue;
    }
    if (std::abs(ts - t_s) < best_err) {
      best_err = std::abs(ts - t_s);
      best = e.path();
      best_t = ts;
    }
  }
  return {best, best_t};
}

void write_field_csv(const fs::path& path, const std::string& liquid_run, const fs::path& snapshot,
                     double t_s, double kernel_width_m, const analysis::FieldCompareResult& fc) {
  atomic_write(path, [&](std::ostream& os) {
    os << "# pressure impulse (" << liquid_run << ") against coarse-grained DEM ("
       << snapshot.filename().string() << ", t = " << t_s << " s after the stop, kernel width "
       << kernel_width_m << " m), pre-impact frame, / U0; correlation of v_r "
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
}

/// The granular run a field run is compared with: seed 0 at the same L_G, the first H and d.
std::size_t field_partner(const Case& c, const std::vector<StudyJob>& jobs,
                          const std::vector<BatchResult>& res, std::size_t i) {
  for (std::size_t k = 0; k < jobs.size(); ++k)
    if (jobs[k].medium == Medium::granular && jobs[k].repeat == 0 && res[k].ok() &&
        jobs[k].pt.fill_height_m == jobs[i].pt.fill_height_m &&
        jobs[k].pt.drop_height_m == c.reals("comparison.drop_heights_m").front() &&
        jobs[k].pt.particle_diameter_m == c.reals("comparison.particle_diameters_m").front())
      return k;
  return jobs.size();
}

}  // namespace

std::vector<StudyJob> plan_study(const Case& c, const fs::path& outdir, bool for_validation) {
  return StudyPlanner(c, outdir, for_validation).plan();
}

std::vector<BatchResult> run_study(const std::vector<StudyJob>& jobs,
                                   const std::vector<double>& expected_s, int threads,
                                   RunContext& ctx, BatchCounts& n) {
  std::vector<BatchResult> res(jobs.size());
  for (const bool dependent : {false, true}) {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      if ((jobs[i].depends >= 0) != dependent) continue;
      if (dependent && !res[static_cast<std::size_t>(jobs[i].depends)].ok()) {
        res[i].status = "failed (its prepared state " + jobs[jobs[i].depends].name + " failed)";
        ++n.failed;
        continue;
      }
      idx.push_back(i);
    }
    if (idx.empty()) continue;
    // Longest first: dealt round-robin to the ranks, the runs then end at about the same time.
    std::stable_sort(idx.begin(), idx.end(),
                     [&](std::size_t a, std::size_t b) { return expected_s[a] > expected_s[b]; });
    std::vector<BatchJob> part;
    for (std::size_t i : idx) part.push_back(batch_job(jobs[i]));
    BatchCounts pn;
    const auto pres = run_batch(part, threads, ctx, &pn);
    for (std::size_t k = 0; k < idx.size(); ++k) res[idx[k]] = pres[k];
    n.reused += pn.reused;
    n.ran += pn.ran;
    n.failed += pn.failed;
    n.incomplete += pn.incomplete;
  }
  return res;
}

void gather_study(const Case& c, const std::vector<StudyJob>& jobs,
                  const std::vector<BatchResult>& res, RunContext& ctx) {
  write_comparison_csv(c, jobs, res, ctx);
  write_timing_csv(jobs, res, ctx);
  write_stats_csv(jobs, res, ctx);
  for (Medium m : kMedia) {
    std::vector<double> v;
    for (std::size_t i = 0; i < jobs.size(); ++i)
      if (jobs[i].medium == m && res[i].ok() && std::isfinite(num(res[i].summary, "vjet_over_U0")))
        v.push_back(num(res[i].summary, "vjet_over_U0"));
    if (!v.empty())
      ctx.summary.set(std::string(medium_name(m)) + "_vjet_over_U0_mean", sample_stats(v).mean);
  }
}

void compare_fields(const Case& c, const std::vector<StudyJob>& jobs,
                    const std::vector<BatchResult>& res, RunContext& ctx) {
  const double D_T = c.real("scene.tube_inner_diameter_m");
  bool first = true;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (jobs[i].medium != Medium::field || !res[i].ok()) continue;
    const std::size_t g = field_partner(c, jobs, res, i);
    if (g == jobs.size()) continue;
    const auto [snap, snap_t] = nearest_snapshot(jobs[g].dir, c.real("comparison.field_time_s"));
    if (snap.empty()) {
      ctx.log.warn("field comparison: no grain snapshot in " + jobs[g].dir.string());
      continue;
    }
    const auto liq = analysis::read_impulse_field(jobs[i].dir / "fields.h5");
    const auto grains = analysis::read_grain_snapshot(snap);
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
    write_field_csv(ctx.path(name), jobs[i].name, snap, snap_t, p.kernel_width_m, fc);
    ctx.log.info("field comparison L_G = " + format_number(jobs[i].pt.fill_height_m, 12) +
                 " m: correlation of v_r " + format_number(fc.cmp.correlation_r, 12) + ", of v_z " +
                 format_number(fc.cmp.correlation_z, 12) + ", relative L2 " +
                 format_number(fc.cmp.relative_l2, 12) + " over " +
                 std::to_string(fc.cmp.n_points) + " points -> " + name);
    if (!first) continue;
    // field_correlation: the mean of the per-component correlations (see
    // analysis::FieldComparison: the stacked one is dominated by the mean upward flow).
    ctx.summary.set("field_correlation", 0.5 * (fc.cmp.correlation_r + fc.cmp.correlation_z));
    ctx.summary.set("field_correlation_vr", fc.cmp.correlation_r);
    ctx.summary.set("field_correlation_vz", fc.cmp.correlation_z);
    ctx.summary.set("field_correlation_stacked", fc.cmp.correlation);
    ctx.summary.set("field_relative_l2", fc.cmp.relative_l2);
    ctx.summary.set("field_points", fc.cmp.n_points);
    ctx.summary.set("field_fill_height_m", jobs[i].pt.fill_height_m);
    ctx.summary.set("field_dem_time_s", snap_t);
    ctx.summary.set("field_dem_n_particles", num(res[g].summary, "n_particles"));
    first = false;
  }
}

std::vector<BatchJob> contact_angle_jobs(const Case& c, const fs::path& outdir) {
  std::vector<BatchJob> out;
  const fs::path liq = case_path(c, "comparison.liquid_case");
  if (liq.empty()) return out;
  ScenePoint p;
  p.tube_inner_diameter_m = c.real("scene.tube_inner_diameter_m");
  p.rebound_velocity_m_per_s = c.real("scene.rebound_velocity_m_per_s");
  const auto fills = c.reals("comparison.fill_heights_m");
  p.fill_height_m = fills[fills.size() / 2];
  p.drop_height_m = c.reals("comparison.drop_heights_m").front();
  for (double th : c.reals("comparison.contact_angles_deg")) {
    std::ostringstream nm;
    nm << "theta" << th << "_LG" << mm(p.fill_height_m) << "_H" << mm(p.drop_height_m);
    Overrides o = liquid_sets(p);
    append(o, extra_overrides(c, Medium::liquid));
    o.push_back(set_real("liquid.contact_angle_deg", th));
    out.push_back({nm.str(), liq, to_set_arguments(o), outdir / nm.str()});
  }
  return out;
}

std::vector<ConvergeStudy> converge_studies(const Case& c) {
  std::vector<ConvergeStudy> out;
  for (const auto& r : c.records("comparison.converge")) {
    fs::path p = r.str("case");
    if (p.is_relative()) p = c.file.parent_path() / p;
    ConvergeStudy st{r.str("name"), p, {}};
    for (const auto& o : c.records("comparison.converge_set"))
      if (o.str("name") == st.name) st.sets.push_back(o.str("key") + "=" + o.str("value"));
    out.push_back(st);
  }
  return out;
}

std::pair<double, double> job_seconds(const Case& c, const Registry& reg, const StudyJob& j,
                                      int threads) {
  const double rate = c.real("comparison.estimate_particle_steps_per_s") * std::max(1, threads);
  const double liquid_s = c.real("comparison.estimate_liquid_run_s");
  const Case pc = load_case(j.case_file, to_set_arguments(j.overrides), *c.schema);
  const Runner* r = reg.find(pc.str("run.kind"));
  if (!r || !r->cost) return {0.0, 0.0};
  const RunCost cost = r->cost(pc);
  const bool prepared = j.depends >= 0;  // starts from another run's state: the impact only
  const double lo = cost.measure_particle_steps + (prepared ? 0 : cost.prepare_particle_steps_lo);
  const double hi = cost.measure_particle_steps + (prepared ? 0 : cost.prepare_particle_steps_hi);
  return {cost.liquid_runs * liquid_s + lo / rate, cost.liquid_runs * liquid_s + hi / rate};
}

std::pair<double, double> estimate_study_seconds(const Case& c, const Registry& reg, int threads) {
  double lo = 0, hi = 0;
  for (const auto& j : plan_study(c, "/nonexistent", true)) {
    const auto [a, b] = job_seconds(c, reg, j, threads);
    lo += a;
    hi += b;
  }
  return {lo, hi};
}

}  // namespace fj::coupling
