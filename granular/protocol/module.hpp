// focusjet granular/protocol: the impact-induced granular jet (run kind `granular.jet`).
#pragma once
#include "common/registry.hpp"

namespace fj::granular::protocol {
void register_module(Registry& r);
}
