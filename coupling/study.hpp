// focusjet coupling: the comparison study (run.kind = "comparison") as a pipeline of typed steps.
//
// One case describes the scene once: the tube, the fill heights L_G, the drop heights H and the
// grain sizes, with a base case per solver: a liquid jet case (liquid.jet), the same with the
// cavitating bottom history, a pressure-impulse case for the velocity field right after the stop
// (liquid.pressure_impulse) and a granular jet case (granular.jet). coupling/mapping.hpp gives
// every solver the same U0 and geometry (the DEM the scaled tube with the same L_G / D_T). The
// steps:
//   plan_study      the runs (StudyJob: a medium, a scene point, a seed, typed overrides, and the
//                   prepared state of another run it starts from);
//   run_study       the resumable, MPI-distributed batch of common/batch.hpp, in two phases (the
//                   runs that prepare a packing, then those that start from one);
//   gather_study    OUTDIR/comparison.csv (one row per run), comparison_timing.csv,
//                   comparison_stats.csv (mean, standard deviation and standard error over the
//                   seeds of every medium, L_G, H, d);
//   compare_fields  OUTDIR/field_comparison_LG<mm>.csv: the pressure impulse against the
//                   coarse-grained DEM (the paper's Fig. 5) and its summary keys.
// Paper: Kobayashi, Pradipto & Tagawa, "Granular focused jet" (Figs. 3 and 5).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "common/batch.hpp"
#include "common/registry.hpp"
#include "coupling/mapping.hpp"

namespace fj::coupling {

/// What a run of the study simulates.
enum class Medium {
  liquid,             ///< liquid jet, impulsive stop
  liquid_cavitation,  ///< liquid jet with the cavitating bottom history
  field,              ///< pressure-impulse field right after the stop
  granular,           ///< DEM jet, curved surface
  granular_flat,      ///< DEM jet, flat surface, from the settled packing of a curved run
  granular_gas,       ///< DEM jet with the pore gas, from the prepared packing of a curved run
  liquid_sequence,    ///< liquid jet carried to the frames of the paper's Fig. 2
  granular_sequence   ///< DEM jet carried to the frames of the paper's Fig. 4
};

inline constexpr std::array kMedia = {Medium::liquid,          Medium::liquid_cavitation,
                                      Medium::field,           Medium::granular,
                                      Medium::granular_flat,   Medium::granular_gas,
                                      Medium::liquid_sequence, Medium::granular_sequence};

/// The medium's name in comparison.csv, run names and [[comparison.set]] (e.g. "granular_flat").
const char* medium_name(Medium m);
/// True for the DEM media (granular, granular_flat, granular_gas, granular_sequence).
bool is_granular(Medium m);
/// The comparison.* key naming the base case of the medium's runs.
const char* base_case_key(Medium m);
/// The run.kind that base case must have.
const char* base_case_kind(Medium m);

/// One run of the study.
struct StudyJob {
  Medium medium = Medium::liquid;
  ScenePoint pt;
  int repeat = 0;           ///< seed index (DEM)
  DemMapping dem;           ///< the scaled DEM tube (DEM media)
  std::string name;         ///< run directory name under OUTDIR/runs
  fs::path case_file;       ///< base case
  Overrides overrides;      ///< this run's scene, seed and [[comparison.set]] entries
  fs::path dir;             ///< run directory
  long depends = -1;        ///< the job whose stage checkpoint this one starts from, or -1
  std::string start_stage;  ///< that checkpoint's stage (granular protocol), when depends >= 0
};

/// The runs of a study written to `outdir`. With `for_validation`, jobs that start from another
/// job's checkpoint are given without it (it does not exist yet), so their case validates as a
/// fresh one.
std::vector<StudyJob> plan_study(const Case& c, const fs::path& outdir,
                                 bool for_validation = false);

/// Runs every job not finished yet: first those that prepare their own state, then those that
/// start from one (a dependent job whose preparation failed is failed without running); within
/// each, the longest expected first (`expected_s`, one per job), so that the round-robin deal to
/// MPI ranks balances them.
std::vector<BatchResult> run_study(const std::vector<StudyJob>& jobs,
                                   const std::vector<double>& expected_s, int threads,
                                   RunContext& ctx, BatchCounts& counts);

/// Writes comparison.csv, comparison_timing.csv and comparison_stats.csv, and the mean
/// V_jet/U0 of every medium into the study's summary.
void gather_study(const Case& c, const std::vector<StudyJob>& jobs,
                  const std::vector<BatchResult>& res, RunContext& ctx);

/// For every L_G with a field run: the pressure impulse against the coarse-grained DEM
/// snapshot nearest comparison.field_time_s after the stop (first H, first d, seed 0).
void compare_fields(const Case& c, const std::vector<StudyJob>& jobs,
                    const std::vector<BatchResult>& res, RunContext& ctx);

/// Liquid jet runs of the comparison's liquid case at its middle fill height and first drop
/// height for each contact angle of comparison.contact_angles_deg, into outdir/theta*.
std::vector<BatchJob> contact_angle_jobs(const Case& c, const fs::path& outdir);

/// One convergence study of [[comparison.converge]]: its directory name, case and overrides.
struct ConvergeStudy {
  std::string name;
  fs::path case_file;
  std::vector<std::string> sets;
};
std::vector<ConvergeStudy> converge_studies(const Case& c);

/// Expected run time of one job [s], lower and upper bound (see estimate_study_seconds).
std::pair<double, double> job_seconds(const Case& c, const Registry& reg, const StudyJob& j,
                                      int threads);

/// Expected run time of a comparison case [s], lower and upper bound, from each run's own cost
/// estimate (Runner::cost of `reg`) at the throughputs comparison.estimate_particle_steps_per_s
/// (per thread) and comparison.estimate_liquid_run_s, on `threads` threads.
std::pair<double, double> estimate_study_seconds(const Case& c, const Registry& reg, int threads);

/// Declares the comparison.* keys and the "comparison" run kind.
void register_study(Registry& r);

}  // namespace fj::coupling
