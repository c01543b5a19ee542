// focusjet liquid jet module: free-surface potential-flow jet in the stopped tube.
#pragma once
#include "common/registry.hpp"

namespace fj::liquid::jet {
void register_module(Registry& r);
}
