// focusjet granular: building a DEM system from a case (materials, particles, walls, dt checks).
#pragma once

#include <memory>
#include <string>

#include "common/format.hpp"
#include "common/output.hpp"
#include "common/schema.hpp"
#include "granular/system.hpp"

namespace fj::granular {

/// Time-step report of a case: Rayleigh time, Hertz time at the highest expected speed, dt.
struct StepReport {
  double rayleigh_time_s = 0;  ///< min over grains
  double hertz_time_s = 0;     ///< min over contacts at max_impact_speed (inf when at rest)
  double max_impact_speed_m_per_s = 0;
  double dt_s = 0;
};

/// Builds the system of a granular.particles case (not yet initialised: call init()).
/// The 3-vector of a case's 3-element array (an out-of-range index throws).
Vec3 v3(const std::vector<double>& v);

std::unique_ptr<System> build_system(const Record& cfg);
/// The impact probe reads each contact's stored normal force and overlap, bookkeeping kept only
/// with granular.energy_tracking: throws a CaseError naming that key when it is false (what: the
/// setting that needs it).
void require_energy_tracking(const Record& cfg, const std::string& what);
/// The contact-model name of a case ("hertz/mindlin/<rolling>/<cohesion>").
std::string model_name(const Record& cfg);
/// Chooses dt and checks it against the Rayleigh and Hertz limits (throws RunRefused naming the
/// limit unless granular.force_dt). Call after init() (initial overlaps enter the speed bound).
StepReport choose_dt(const Record& cfg, System& s);
/// Refuses initial overlaps beyond granular.max_initial_overlap_fraction of R*.
void check_initial_overlaps(const Record& cfg, const System& s);

}  // namespace fj::granular
