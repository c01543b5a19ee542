// focusjet granular gas module: the pore-gas case keys (granular.gas_*) and its run kinds.
#pragma once

#include "common/registry.hpp"
#include "granular/gas/coupling.hpp"

namespace fj::granular::gas {
/// Declares granular.gas, the granular.gas_* keys and the granular.gas_terzaghi run kind.
void register_module(Registry& r);
/// True if the case couples the pore gas to its grains (granular.gas = "darcy").
bool gas_enabled(const Case& c);
/// Refuses (CaseError: key and allowed range) a gas grid that does not cover the tube of radius
/// tube_radius_m and length tube_length_m, or whose cells are smaller than a grain.
void validate_coupling(const Case& c, double tube_radius_m, double tube_length_m);
/// The coupling of a case's grains to the pore gas in that tube (axis x = y = 0, bottom z = 0).
CouplingParams coupling_params(const Case& c, double tube_radius_m, double tube_length_m);
}  // namespace fj::granular::gas
