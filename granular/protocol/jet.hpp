// focusjet granular/protocol: the impact-induced granular jet protocol of Kobayashi, Pradipto &
// Tagawa, "Granular focused jet" (Figs. 4-8), on the DEM engine (granular/system.hpp).
//
// Stages (each a name, an end criterion and a checkpoint <outdir>/checkpoints/<name>.restart
// with a JSON sidecar <name>.json holding the protocol state; granular/protocol/jet_impl.hpp):
//   settle    fill the tube with N grains on a jittered lattice and settle under gravity until the
//             rms speed falls below a threshold (optionally with a softer Young's modulus and its
//             larger Rayleigh step, as the LIGGGHTS baseline poured at E = 5 MPa), or read a
//             settled packing (LAMMPS data file, the anchors' fast path);
//   meniscus  concave surface only. "carve_hold" (default, the LIGGGHTS baseline's
//   in.jet.liggghts):
//             delete the grains within R_c + d/2 of a centre d/2 below the bed top and hold the
//             crater with the hemispherical cap (radius R_c = 0.98 R_T) until impact. "press":
//             lower the cap at a set speed until its equator reaches the bed top; if the cap's
//             overlap with a grain exceeds a jam limit (it does: the cap-wall gap is a fraction of
//             a grain) the press is abandoned, the run logs it and carves instead;
//   relax     run until the rms grain speed falls below a fraction of U0 (or a time limit), so
//             that every bed enters the impact in the same state;
//   withdraw  (cap_release = "withdraw") lift the cap at a set speed until clear, then stabilise;
//             with cap_release = "at_impact" the cap vanishes at the stop (LIGGGHTS baseline);
//   impact    the impulsive stop: tube frame (walls at rest, every grain gets -U0, gravity on) or
//             lab frame (grains keep their velocity, tube and bottom move up at U0; the frame that
//             fell with the tube, i.e. the pre-impact frame); run to the measurement time.
// U0 = sqrt(2 g H) + V' (the paper's Eq. 1, scene.drop_height_m, scene.rebound_velocity_m_per_s).
#pragma once

#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/registry.hpp"
#include "granular/protocol/observables.hpp"
#include "granular/protocol/schedule_wall.hpp"
#include "granular/system.hpp"

namespace fj::granular::protocol {

struct JetConfig {
  // grains and material
  int n_particles = 2000;
  double diameter_m = 45e-6;
  std::uint64_t seed = 1;
  Material material;
  std::string rolling = "epsd2";
  std::string cohesion = "sjkr";  ///< none | sjkr | jkr
  double cohesion_value = 1e-3;   ///< sjkr k [J/m^3] or JKR work of adhesion W [J/m^2]
  double dt_rayleigh_fraction = 0.2;
  // geometry
  double tube_diameter_m = 0.9e-3;
  /// height of the tube's rim above its bottom: the tube is open at the top and grains above the
  /// rim fly free (schedule_wall.hpp, OpenTubeWall); a lattice fill taller than the tube settles in
  /// a sleeve that extends the tube upward until the settle stage ends [m]
  double tube_length_m = 6.533e-3;
  double gravity_m_per_s2 = 9.81;
  double U0_m_per_s = 0.767;
  // settle
  std::string packing_file;  ///< LAMMPS data file; empty = fill and settle
  /// keep only the grains of the packing whose centre is below this height (after scaling; 0 =
  /// all): a shorter settled bed with a flat cut surface, relaxed in stage 3
  double packing_max_height_m = 0;
  /// multiply the packing's positions and diameters by this (the same packing in units of d for
  /// another grain size, e.g. 70/45; the tube diameter is a separate key) [-]
  double packing_scale = 1;
  double lattice_spacing_d = 1.05, lattice_jitter_d = 0.04;
  double settle_youngs_modulus_Pa = 0;  ///< 0 = the material's own
  /// sliding friction of grains and walls while settling (< 0 = the material's own): the fill
  /// protocol's packing fraction, frictionless settling packs denser, rough settling looser [-]
  double settle_friction = -1;
  /// the hand-over from the settling modulus to the material's in this many geometric steps of
  /// the modulus (1 = at once), each held for handover_stage_time_s: a bed poured soft holds
  /// overlaps (E_real / E_soft)^(2/3) times the real ones, and switching at once releases their
  /// elastic energy as a bounce of the whole bed that taps it denser
  int handover_stages = 1;
  double handover_stage_time_s = 2e-4;  ///< [s]
  double settle_rms_speed_m_per_s = 2e-3, settle_min_time_s = 1e-3, settle_max_time_s = 0.05;
  // meniscus
  std::string meniscus = "hemisphere";         ///< hemisphere | flat
  std::string meniscus_method = "carve_hold";  ///< carve_hold | press
  double cap_radius_over_RT = 0.98;
  /// carve_hold: 0 = the baseline's hemisphere of cap_radius_over_RT R_T centred d/2 below the
  /// top grain centres; theta > 0 = a spherical crater of R_s = R_T / cos(theta) meeting the wall
  /// at the bed top at the angle theta (the paper's ~30 deg), held by a cap of that radius
  double crater_contact_angle_deg = 0;
  double press_speed_m_per_s = 0.05;
  double jam_overlap_fraction = 0.05;     ///< press jams when a cap overlap exceeds this x r
  std::string cap_release = "at_impact";  ///< at_impact | withdraw
  double withdraw_speed_m_per_s = 0.05, stabilise_time_s = 2e-4;
  // relax
  /// the relax stage ends when the rms grain speed is below this x U0 (0: at relax_max_time_s)
  double relax_rms_speed_over_U0 = 5e-3;
  double relax_min_time_s = 1e-4, relax_max_time_s = 2e-3;
  // impact and measurement
  std::string frame = "tube";  ///< tube | lab
  /// at the stop, discard the residual velocities and spins of the preparation (every grain
  /// exactly at rest in the falling frame, as the LIGGGHTS deck's `set ... vx 0 vy 0 vz -U0`)
  bool reset_velocities_at_stop = false;
  double measurement_time_s = 3e-3, vjet_window_s = 3e-3, vjet_window_start_s = 0;
  /// The paper's Eq. 2 window in its real tube of inner diameter paper_tube_diameter_m (the
  /// case's scene.tube_inner_diameter_m). U0 is the same in both tubes, so the same t U0 / R_T
  /// is matched_window_s() = paper_window_s x tube_diameter_m / paper_tube_diameter_m in the DEM
  /// tube; the impact stage runs at least that long (impact_time_s()).
  double paper_tube_diameter_m = 14.2e-3, paper_window_s = 10e-3;
  double matched_window_s() const {
    return paper_window_s * tube_diameter_m / paper_tube_diameter_m;
  }
  /// Time the impact stage runs after the stop: max(measurement_time_s, matched_window_s()) [s].
  double impact_time_s() const;
  TipParams tip;
  double sample_interval_s = 1e-5;
  /// finer sampling over the first early_sampling_time_s after the stop: the bottom slab's force
  /// peaks within ~1 us of the stop, and I(z) over the front's passage needs ~0.1 us (two steps)
  /// to converge (docs/granular_jet.md, "Impulse")
  double early_sample_interval_s = 1e-7, early_sampling_time_s = 3e-4;
  double slab_thickness_d = 2;
  double arrival_fraction = 0.1;  ///< front_arrivals' fraction of each slab's own peak rise [-]
  /// I(z): the force excess of each slab integrated over [t_a(z), t_a(z) + impulse_window_s] [s]
  double impulse_window_s = 20e-6;
  double snapshot_interval_s = 0;  ///< 0 = none
  std::vector<double> slice_times_s;
  int check_every_steps = 200;  ///< end criteria checked every this many steps
  // restart
  std::string from_checkpoint;  ///< a stage checkpoint (.restart with its .json sidecar)
  bool write_checkpoints = true;
};

/// Reads the granular.* and granular_jet.* keys (relative paths against the case file's folder).
JetConfig jet_config_from(const Case& c);

/// The file name of a stage's checkpoint in <run directory>/checkpoints/: "<stage>.restart"
/// (its sidecar "<stage>.json"); std::invalid_argument for an unknown stage.
std::string stage_checkpoint_name(const std::string& stage);
/// The numbered name "<k>_<stage>.restart", k = 1 (settle) ... 5 (impact), which older run
/// directories carry: read (stage_checkpoint), never written.
std::string numbered_stage_checkpoint_name(const std::string& stage);
/// A stage's checkpoint in run_dir: <run_dir>/checkpoints/<stage_checkpoint_name(stage)>, or the
/// numbered name of an older run directory if only that one exists.
std::filesystem::path stage_checkpoint(const std::filesystem::path& run_dir,
                                       const std::string& stage);
/// The prepared bed of a run directory: the checkpoint after the last preparation stage
/// (withdraw), the state just before the stop; another impact (another H, frame or dt) starts
/// from it with granular_jet.from_checkpoint.
std::filesystem::path prepared_checkpoint(const std::filesystem::path& run_dir);

/// Height of n grains of diameter d in a tube of diameter D_T at random close packing (0.64),
/// a lower bound of the height of any bed they settle into [m].
double densest_bed_height_m(int n, double diameter_m, double tube_diameter_m);

/// How many stages the checkpoint `restart` (its .json sidecar) was written after (1 settle ...
/// 5 impact); throws RunRefused naming the sidecar if it is missing or unreadable.
int checkpoint_stages_done(const std::filesystem::path& restart);

/// The Rayleigh time of the case's grains (granular.* material, granular.particle_diameter_m);
/// the impact's step is granular_jet.dt_rayleigh_fraction of it [s].
double jet_rayleigh_time_s(const Case& c);
/// The same for a configuration; E > 0 replaces the Young's modulus (the soft settle) [s].
double jet_rayleigh_time_s(const JetConfig& c, double youngs_modulus_Pa = 0);

/// Estimated cost of one stage of a jet run: its step dt_s and the range of its steps (an
/// end criterion may stop it anywhere between its minimum and maximum time), and the same in
/// particle-steps (n_particles x steps; the carved grains are not subtracted).
struct StageCost {
  std::string stage;
  double dt_s = 0, steps_min = 0, steps_max = 0, particle_steps_min = 0, particle_steps_max = 0;
};
/// The five stages' costs of a run of c from its start (a packing file: no settle steps; a
/// from_checkpoint: the stages it skips are left out). n_particles is c.n_particles (the case's
/// granular.n_particles, also for a packing file).
std::vector<StageCost> jet_cost_estimate(const JetConfig& c);

/// One finished stage.
struct StageRecord {
  std::string name, ended_by;  ///< "criterion", "time", "skipped", "loaded", "jammed"...
  std::int64_t steps = 0;
  double time_s = 0, rms_speed_m_per_s = 0, wall_s = 0;
  std::filesystem::path checkpoint;
};

/// Results of the impact stage.
struct JetResults {
  std::vector<double> t_s, tip_z_m;  ///< tip trajectory relative to the tube, t from the impact
  /// the tip's velocity relative to the tube: the mean v_z of the grains that form the tip (the
  /// top_count highest of the connected axial column; NaN where no tip) [m/s]
  std::vector<double> tip_vz_m_per_s;
  /// V_jet (Eq. 2, tube frame) over [0, matched_window_s] (JetConfig::matched_window_s) [m/s]
  double vjet_matched_m_per_s = std::numeric_limits<double>::quiet_NaN();
  double matched_window_s = 0;
  std::vector<double> tip_vz_max_m_per_s;  ///< fastest axial grain relative to the tube
  Slabs slabs;
  std::vector<std::vector<double>> slab_force_N;  ///< [sample][slab] mean |F_contact|
  std::vector<std::vector<double>> slab_rise_N;   ///< [slab][sample] F - F(stop) of each slab
  /// observables that could not be measured, by their summary.json key (vjet_over_U0,
  /// stress_wave_arrival_s, stress_wave_speed_m_per_s, impulse_ratio_meniscus_over_bottom,
  /// impulse_ratio_to_arrival_meniscus_over_bottom), each with its reason; the others are measured
  std::map<std::string, std::string> missing;
  std::vector<Dissipation> dissipated;  ///< since impact, per sample [J]
  double impact_kinetic_J = 0;
  double prestop_rms_speed_m_per_s = 0;  ///< rms grain speed just before the stop [m/s]
  /// Energy balance in the tube frame (walls at rest): the largest |sum of the dissipation
  /// buckets - loss of mechanical energy| over the regular samples before the first grain was
  /// lost, / impact_kinetic_J, with its sign (> 0: the buckets count more than was lost); NaN in
  /// the lab frame, whose moving walls do work [-]. docs/granular_jet.md, "Energy balance".
  double energy_balance_residual = std::numeric_limits<double>::quiet_NaN();
  double energy_balance_until_s = 0;  ///< time after the stop of the last sample checked [s]
  /// work done on the grains from the stop to the end by the forces of JetProtocol::
  /// external_work_J (the pore gas), a term of the energy balance above [J]
  double external_work_J = 0;
  /// arrival of the stress front at the meniscus slab (front_arrivals; NaN: missing) [s]
  double t_arrival_s = std::numeric_limits<double>::quiet_NaN();
  /// stress-wave speed from |F|(z,t): least-squares slope of z against the arrival time of the
  /// slabs from the bottom to the meniscus (same arrival criterion as t_arrival_s) [m/s]; NaN if
  /// fewer than 3 slabs were reached
  double wave_speed_m_per_s = 0;
  /// the Hertzian-chain estimate (Nesterenko): 0.6802 (2 E / (pi rho (1 - nu^2)))^(2/5) U0^(1/5)
  double wave_speed_estimate_m_per_s = 0;
  /// mass-weighted mean vertical velocity of the bed relative to the tube at the end [m/s]
  double bed_mean_vz_end_m_per_s = 0;
  int meniscus_slab = 0;
  /// arrival time of the front at each slab (observables.hpp, front_arrivals; NaN: not reached)
  std::vector<double> slab_arrival_s;
  /// I(z) per slab: integral of F(z,t) - F(z,0) over [t_a(z), t_a(z) + impulse_window_s] (0
  /// where the front never arrived, NaN where the window is not covered by the measurement)
  std::vector<double> impulse_N_s;
  /// the older I(z): integral of F(z,t) from the stop to t_arrival_s (static load included;
  /// NaN without an arrival)
  std::vector<double> impulse_to_arrival_N_s;
  /// impulse_ratio = I_m / I_b of impulse_N_s (NaN if undefined), impulse_ratio_to_arrival of
  /// impulse_to_arrival_N_s
  double vjet_m_per_s = std::numeric_limits<double>::quiet_NaN(),
         vjet_slope_m_per_s = std::numeric_limits<double>::quiet_NaN(),
         impulse_ratio = std::numeric_limits<double>::quiet_NaN(),
         impulse_ratio_to_arrival = std::numeric_limits<double>::quiet_NaN();
  double packing_fraction = 0, packing_fraction_global = 0, fill_height_m = 0;
  double surface_axis_m = 0, surface_wall_m = 0;
  /// the jet's full width at half maximum of its rise at the end of the window, half-way between
  /// the crater's pole at the stop and the tip (jet_width_half_max) [m]; the grains it used
  double jet_width_m = std::numeric_limits<double>::quiet_NaN();
  int jet_width_slab_grains = 0;
  /// the crater's radius: the cap's (hemisphere) or R_T / cos(theta) (spherical crater) [m]; 0 flat
  double crater_radius_m = 0;
  MeniscusFit meniscus;
  int profile_bins = 0;  ///< radial bins of the surface profile that held grains
  std::size_t n_particles = 0, carved = 0;
  std::int64_t lost = 0, steps_total = 0, impact_steps = 0;
  bool press_jammed = false;
  std::vector<StageRecord> stages;
};

/// The observables derived from the sampled series of an impact stage (res.t_s, tip_z_m,
/// slab_force_N, slabs, meniscus_slab): V_jet over the case's and the matched window, the front's
/// arrival at each slab and at the meniscus, the wave speed, the impulses and their ratios. What
/// cannot be measured is left NaN and listed in res.missing with its reason; t_meas is the
/// measured time after the stop [s]; log (optional) receives warnings.
void derive_jet_observables(JetResults& res, const JetConfig& c, double t_meas, Log* log = nullptr);

/// Runs the protocol. outdir receives checkpoints/ and the output files; log/timers may be null.
/// `on_stage` (optional) is called after each stage with the system (tests).
class JetProtocol {
 public:
  JetProtocol(JetConfig cfg, std::filesystem::path outdir, Log* log = nullptr,
              Timers* timers = nullptr);
  ~JetProtocol();
  JetResults run();
  std::function<void(const std::string& stage, const System&)> on_stage;
  /// `step_hook` (optional) is called after every step of the stages from step_hook_from on (the
  /// pore gas: granular/gas/coupling.hpp).
  std::function<void(System&)> step_hook;
  std::string step_hook_from = "meniscus";
  /// `external_work_J` (optional): the work done on the grains so far by the forces the step
  /// hook adds [J]; the impact stage's energy balance books its change since the stop.
  std::function<double()> external_work_J;
  /// The system as the last stage left it.
  const System& system() const;
  /// The system's time of the impulsive stop [s]; NaN before the impact stage has begun.
  double stop_time_s() const;
  /// The stage names in order.
  static const std::vector<std::string>& stage_names();

 private:
  struct Impl;  // granular/protocol/jet_impl.hpp
  std::unique_ptr<Impl> m_;
};

/// Registers granular.meniscus, the granular_jet.* keys and the `granular.jet` run kind.
void register_jet(Registry& r);

}  // namespace fj::granular::protocol
