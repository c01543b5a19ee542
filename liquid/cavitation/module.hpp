// focusjet cavitation module: compressibility, cavitation number and bubble dynamics of the liquid
// column (cavitation.*, impact.*, bubble.* keys; run kind liquid.cavitation). See
// docs/cavitation.md and the headers beside this one for the models and their sources.
#pragma once
#include "common/registry.hpp"

namespace fj::liquid::cavitation {
void register_module(Registry& r);
}
