// focusjet granular (DEM) module: case keys and run kinds.
#pragma once
#include <filesystem>
#include <string>

#include "common/registry.hpp"
#include "granular/material.hpp"

namespace fj::granular {
/// Declares the granular.* keys and the granular run kinds.
void register_module(Registry& r);
/// The material of the keys `<pre>density_kg_per_m3`, `<pre>youngs_modulus_Pa`, ... of a case or
/// a [[granular.materials]] entry (pre = "granular." for the case's one material).
Material material_from(const Record& r, const std::string& pre, const std::string& name);
}  // namespace fj::granular
