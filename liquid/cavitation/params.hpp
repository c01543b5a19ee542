// focusjet cavitation: the parameters of the cavitation physics, read from a case in one place
// (cavitation_params_from) as typed values: the scene, the liquid, the 1-D column and tube wall
// (cavitation.*), the impact (impact.*) and the nuclei at the bottom (bubble.*). The physics
// (check.hpp, simulate.hpp) takes them, not the case. The reader refuses what the physics cannot
// run (a key error naming the file, the key and what is allowed), so the physics needs no case.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/error.hpp"
#include "common/registry.hpp"
#include "common/scene.hpp"
#include "liquid/cavitation/bubble.hpp"
#include "liquid/cavitation/impact.hpp"

namespace fj::liquid::cavitation {

/// liquid.*: the liquid of the column.
struct LiquidProps {
  double density_kg_per_m3 = 0;
  double surface_tension_N_per_m = 0;
  double kinematic_viscosity_m2_per_s = 0;
};

/// cavitation.*: the liquid's compressibility, the tube wall and the 1-D column.
struct ColumnKeys {
  double reference_pressure_Pa = 0;  ///< p_r
  double vapour_pressure_Pa = 0;     ///< p_v
  double sound_speed_m_per_s = 0;    ///< bulk sound speed of the liquid
  bool wall_compliance = true;       ///< Korteweg speed of the liquid in the elastic tube
  double tube_wall_thickness_m = 0, tube_youngs_modulus_Pa = 0, tube_poisson_ratio = 0;
  double tube_density_kg_per_m3 = 0;
  std::string bottom_impedance;            ///< glass | rigid | value
  double bottom_impedance_Pa_s_per_m = 0;  ///< with bottom_impedance = value
  std::string separation_threshold;        ///< vapour | blake | none
  int grid_cells = 0;
  double end_time_s = 0;  ///< simulated time after contact (column and bubbles)
};

/// impact.*: the tube's deceleration history.
struct ImpactKeys {
  std::string model;  ///< hertz | pulse | table | tube
  double shell_stiffness_N_per_m = 0;
  PulseShape pulse_shape = PulseShape::HalfSine;
  double duration_s = 0;  ///< pulse duration
  /// impact.model = table: the table of impact.table_file, read and checked against U0
  ImpactLoading table;
  double tube_mass_kg = 0;
  double floor_youngs_modulus_Pa = 0, floor_poisson_ratio = 0;
  double restitution_coefficient = 0;  ///< Hertz only
};

/// bubble.*: the nuclei at the bottom.
struct BubbleKeys {
  std::string include;  ///< auto | on | off
  std::string model_name;
  BubbleModel model = BubbleModel::KellerMiksis;
  Stepper stepper = Stepper::msbdf;
  double tait_exponent = 0, tait_B_Pa = 0;  ///< Gilmore only (B = 0: from the sound speed)
  double rtol = 0, atol = 0;
  std::int64_t max_steps = 0;
  double polytropic_exponent = 1;
  int nuclei_count = 0;
  double nucleus_median_radius_m = 0, nucleus_log_std = 0;
};

struct CavitationParams {
  Scene scene;
  LiquidProps liquid;
  ColumnKeys column;
  ImpactKeys impact;
  BubbleKeys bubble;
  /// cavitation.separation_threshold = blake without a surface tension: refused by the runs of
  /// the column (simulate_cavitation), not by those that only need the impact
  std::optional<CaseError> blake_refusal;
};

/// Every key the cavitation physics uses, read once; throws CaseError naming file and key when
/// the impact cannot be built (the impact speed, restitution with another model than hertz, the
/// rebound given twice or above the impact speed, a missing or inconsistent impact table).
CavitationParams cavitation_params_from(const Case& c);

}  // namespace fj::liquid::cavitation
