// focusjet granular/protocol: the granular jet protocol (see jet.hpp).
#include "granular/protocol/jet.hpp"

#include "granular/protocol/jet_impl.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "granular/module.hpp"
#include "granular/protocol/util.hpp"

namespace fj::granular::protocol {

namespace {

using json = nlohmann::json;

/// V_jet (Eq. 2 over the case's window and over the matched window) from the tip trajectory.
void derive_vjet(JetResults& res, const JetConfig& C) {
  // drop samples without a tip (NaN): there are none unless every axial grain was lost
  std::vector<double> tt, zz;
  for (std::size_t k = 0; k < res.t_s.size(); ++k)
    if (std::isfinite(res.tip_z_m[k])) {
      tt.push_back(res.t_s[k]);
      zz.push_back(res.tip_z_m[k]);
    }
  res.matched_window_s = C.matched_window_s();
  res.vjet_matched_m_per_s = res.vjet_m_per_s = res.vjet_slope_m_per_s =
      std::numeric_limits<double>::quiet_NaN();
  const double t_end = tt.empty() ? 0.0 : tt.back();
  if (tt.size() < 2 || !(tt.front() <= 0) ||
      t_end <
          std::max(res.matched_window_s, C.vjet_window_start_s + C.vjet_window_s) * (1 - 1e-9)) {
    res.missing["vjet_over_U0"] = tt.size() < 2
                                      ? "the jet tip was not found (no grain near the axis)"
                                      : "the jet tip was found only until " + format_number(t_end) +
                                            " s after the stop (every axial grain lost)";
    return;
  }
  res.vjet_matched_m_per_s = vjet_displacement(tt, zz, 0.0, res.matched_window_s);
  res.vjet_m_per_s = vjet_displacement(tt, zz, C.vjet_window_start_s, C.vjet_window_s);
  res.vjet_slope_m_per_s = slope_fit(tt, zz, C.vjet_window_start_s + 0.5 * C.vjet_window_s,
                                     C.vjet_window_start_s + C.vjet_window_s);
}

/// The stress front: each slab's arrival (front_arrivals), the arrival at the meniscus slab and
/// the wave speed; what cannot be measured goes to res.missing with its reason.
void derive_front(JetResults& res, const JetConfig& C, double t_meas) {
  const std::size_t ns = res.t_s.size();
  const auto nslab = static_cast<std::size_t>(res.slabs.n);
  res.slab_rise_N.assign(nslab, std::vector<double>(ns));
  for (std::size_t s = 0; s < nslab; ++s)
    for (std::size_t k = 0; k < ns; ++k)
      res.slab_rise_N[s][k] = res.slab_force_N[k][s] - res.slab_force_N[0][s];
  res.slab_arrival_s = front_arrivals(res.t_s, res.slab_rise_N, C.arrival_fraction);
  const auto um = static_cast<std::size_t>(res.meniscus_slab);
  res.t_arrival_s = res.slab_arrival_s[um];
  if (!std::isfinite(res.t_arrival_s)) {
    std::size_t reached = 0;
    while (reached < um && std::isfinite(res.slab_arrival_s[reached])) ++reached;
    res.missing["stress_wave_arrival_s"] = "the stress front was followed up to slab " +
                                           std::to_string(reached) + " of " + std::to_string(um) +
                                           " (the meniscus slab) within the measurement time " +
                                           format_number(t_meas) + " s: run longer";
  }
  // wave speed: arrival time of every slab from the bottom to the meniscus slab
  std::vector<double> ta, za;
  for (std::size_t s = 0; s <= um; ++s)
    if (std::isfinite(res.slab_arrival_s[s])) {
      ta.push_back(res.slab_arrival_s[s]);
      za.push_back(res.slabs.centre(static_cast<int>(s)));
    }
  res.wave_speed_m_per_s = std::numeric_limits<double>::quiet_NaN();
  if (ta.size() >= 3)
    res.wave_speed_m_per_s = slope_fit(ta, za, -1e300, 1e300);
  else
    res.missing["stress_wave_speed_m_per_s"] = "the front reached " + std::to_string(ta.size()) +
                                               " slab(s) below the meniscus (3 needed for the fit)";
  const Material& m = C.material;
  res.wave_speed_estimate_m_per_s =
      0.6802 *
      std::pow(2 * m.youngs_modulus_Pa /
                   (kPi * m.density_kg_per_m3 * (1 - m.poisson_ratio * m.poisson_ratio)),
               0.4) *
      std::pow(C.U0_m_per_s, 0.2);
}

/// The impulses I(z) over the front's passage at each slab and from the stop to the arrival at
/// the meniscus, and their ratios I_m / I_b (missing with a reason where undefined).
void derive_impulses(JetResults& res, const JetConfig& C, Log* log) {
  const std::size_t ns = res.t_s.size();
  const auto nslab = static_cast<std::size_t>(res.slabs.n);
  const auto um = static_cast<std::size_t>(res.meniscus_slab);
  const bool arrived = std::isfinite(res.t_arrival_s);
  res.impulse_N_s.assign(nslab, 0.0);
  res.impulse_to_arrival_N_s.assign(nslab, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t s = 0; s < nslab; ++s) {
    std::vector<double> y(ns);
    for (std::size_t k = 0; k < ns; ++k) y[k] = res.slab_force_N[k][s];
    if (arrived) res.impulse_to_arrival_N_s[s] = integrate_to(res.t_s, y, res.t_arrival_s);
    const double ta = res.slab_arrival_s[s];
    // a slab the front never reached has no force excess: I = 0
    res.impulse_N_s[s] = std::isfinite(ta) ? integrate_between(res.t_s, res.slab_rise_N[s], ta,
                                                               ta + C.impulse_window_s)
                                           : 0.0;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  res.impulse_ratio = res.impulse_ratio_to_arrival = nan;
  if (!arrived) {
    const std::string why = "no stress-wave arrival at the meniscus (stress_wave_arrival_s)";
    res.missing["impulse_ratio_meniscus_over_bottom"] =
        res.missing["impulse_ratio_to_arrival_meniscus_over_bottom"] = why;
    return;
  }
  if (log && res.t_arrival_s + C.impulse_window_s > C.early_sampling_time_s)
    log->info("warning: the meniscus slab's impulse window ends at " +
              format_number(res.t_arrival_s + C.impulse_window_s) +
              " s, after the early fine sampling (granular_jet.early_sampling_time_s = " +
              format_number(C.early_sampling_time_s) +
              " s): I_m is integrated on the coarse samples");
  const double Ib0 = res.impulse_to_arrival_N_s[0], Im0 = res.impulse_to_arrival_N_s[um];
  if (Ib0 > 0)
    res.impulse_ratio_to_arrival = Im0 / Ib0;
  else
    res.missing["impulse_ratio_to_arrival_meniscus_over_bottom"] =
        "no impulse at the bottom before the arrival";
  const double Ib = res.impulse_N_s[0], Im = res.impulse_N_s[um];
  if (std::isfinite(Im) && Ib > 0)
    res.impulse_ratio = Im / Ib;
  else
    res.missing["impulse_ratio_meniscus_over_bottom"] =
        "the meniscus slab's window [t_a, t_a + impulse_window_s] ends after the measurement "
        "time (run longer)";
}

}  // namespace

void derive_jet_observables(JetResults& res, const JetConfig& C, double t_meas, Log* log) {
  derive_vjet(res, C);
  derive_front(res, C, t_meas);
  derive_impulses(res, C, log);
}

double densest_bed_height_m(int n, double d, double D_T) {
  return static_cast<double>(n) * d * d * d / (6 * 0.64 * 0.25 * D_T * D_T);
}

double JetConfig::impact_time_s() const {
  return std::max(measurement_time_s, matched_window_s());
}

namespace {
/// Position of a stage, 1 (settle) to 5 (impact).
std::size_t stage_number(const std::string& stage) {
  const auto& n = JetProtocol::stage_names();
  const auto it = std::find(n.begin(), n.end(), stage);
  if (it == n.end()) throw std::invalid_argument("no jet protocol stage named '" + stage + "'");
  return static_cast<std::size_t>(it - n.begin()) + 1;
}
}  // namespace

std::string stage_checkpoint_name(const std::string& stage) {
  stage_number(stage);  // (a known stage)
  return stage + ".restart";
}

std::string numbered_stage_checkpoint_name(const std::string& stage) {
  return std::to_string(stage_number(stage)) + "_" + stage + ".restart";
}

std::filesystem::path stage_checkpoint(const std::filesystem::path& run_dir,
                                       const std::string& stage) {
  const auto dir = run_dir / "checkpoints";
  const auto named = dir / stage_checkpoint_name(stage);
  const auto numbered = dir / numbered_stage_checkpoint_name(stage);
  if (!std::filesystem::exists(named) && std::filesystem::exists(numbered)) return numbered;
  return named;
}

std::filesystem::path prepared_checkpoint(const std::filesystem::path& run_dir) {
  return stage_checkpoint(run_dir, "withdraw");
}

json read_checkpoint_sidecar(const std::filesystem::path& restart) {
  std::filesystem::path side = restart;
  side.replace_extension(".json");
  std::ifstream is(side);
  if (!is) throw RunRefused("checkpoint sidecar " + side.string() + " not found");
  json j = json::parse(is, nullptr, false);
  if (!j.is_object() || !j.contains("stages_done") || !j["stages_done"].is_number_integer())
    throw RunRefused("checkpoint sidecar " + side.string() +
                     " is not a jet protocol state (no integer stages_done)");
  return j;
}

int checkpoint_stages_done(const std::filesystem::path& restart) {
  return read_checkpoint_sidecar(restart)["stages_done"].get<int>();
}

double jet_rayleigh_time_s(const JetConfig& c, double E) {
  Material m = c.material;
  if (E > 0) m.youngs_modulus_Pa = E;
  return rayleigh_time_s(m, 0.5 * c.diameter_m);
}

double jet_rayleigh_time_s(const Case& c) {
  return rayleigh_time_s(material_from(c, "granular.", "glass"),
                         0.5 * c.real("granular.particle_diameter_m"));
}

std::vector<StageCost> jet_cost_estimate(const JetConfig& c) {
  int done = 0;  // stages a checkpoint start skips
  if (!c.from_checkpoint.empty()) {
    try {
      done = checkpoint_stages_done(c.from_checkpoint);
    } catch (const RunRefused&) {
      done = 4;  // (an unreadable sidecar is refused by the run itself)
    }
  }
  const double dt = c.dt_rayleigh_fraction * jet_rayleigh_time_s(c);
  const double r = 0.5 * c.diameter_m, Rc = c.cap_radius_over_RT * 0.5 * c.tube_diameter_m;
  const bool curved = c.meniscus != "flat";
  auto stage = [&](const std::string& name, double step, double t_min, double t_max) {
    StageCost s;
    s.stage = name;
    s.dt_s = step;
    s.steps_min = std::ceil(t_min / step);
    s.steps_max = std::ceil(std::max(t_min, t_max) / step);
    s.particle_steps_min = s.steps_min * c.n_particles;
    s.particle_steps_max = s.steps_max * c.n_particles;
    return s;
  };
  std::vector<StageCost> out;
  if (done < 1) {
    const double dts = c.dt_rayleigh_fraction * jet_rayleigh_time_s(c, c.settle_youngs_modulus_Pa);
    out.push_back(c.packing_file.empty()
                      ? stage("settle", dts, c.settle_min_time_s, c.settle_max_time_s)
                      : stage("settle", dts, 0, 0));
  }
  if (done < 2) {
    // press: the cap's pole travels about R_c + 2 d from above the bed to the crater's depth
    const double tp = curved && c.meniscus_method == "press"
                          ? (Rc + 2 * c.diameter_m) / c.press_speed_m_per_s
                          : 0.0;
    out.push_back(stage("meniscus", dt, 0, tp));
  }
  if (done < 3) out.push_back(stage("relax", dt, c.relax_min_time_s, c.relax_max_time_s));
  if (done < 4) {
    const double tw = curved && c.cap_release == "withdraw"
                          ? (Rc + 2 * r) / c.withdraw_speed_m_per_s + c.stabilise_time_s
                          : 0.0;
    out.push_back(stage("withdraw", dt, tw, tw));
  }
  out.push_back(stage("impact", dt, c.impact_time_s(), c.impact_time_s()));
  return out;
}

const std::vector<std::string>& JetProtocol::stage_names() {
  static const std::vector<std::string> n = {"settle", "meniscus", "relax", "withdraw", "impact"};
  return n;
}

JetProtocol::JetProtocol(JetConfig cfg, std::filesystem::path outdir, Log* log, Timers* timers)
    : m_(std::make_unique<Impl>(std::move(cfg), std::move(outdir), log, timers)) {}
JetProtocol::~JetProtocol() = default;

const System& JetProtocol::system() const {
  return *m_->sys;
}

double JetProtocol::stop_time_s() const {
  return m_->t_stop_s;
}

JetResults JetProtocol::run() {
  Impl& M = *m_;
  M.on_stage = on_stage;
  M.step_hook = step_hook;
  M.external_work_J = external_work_J;
  const auto& names = stage_names();
  M.hook_from = std::find(names.begin(), names.end(), step_hook_from) - names.begin() + 1;
  M.start();
  M.stage("settle", &Impl::settle);
  M.stage("meniscus", &Impl::meniscus);
  M.stage("relax", &Impl::relax);
  M.stage("withdraw", &Impl::withdraw);
  M.stage("impact", &Impl::impact);
  return M.results();
}

}  // namespace fj::granular::protocol
