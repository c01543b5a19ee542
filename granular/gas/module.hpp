// focusjet granular gas module: the pore-gas case keys (granular.gas_*) and its run kinds.
#pragma once

#include "common/registry.hpp"

namespace fj::granular::gas {
/// Declares the granular.gas_* keys and the granular.gas_terzaghi run kind.
void register_module(Registry& r);
}  // namespace fj::granular::gas
