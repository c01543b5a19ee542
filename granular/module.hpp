// focusjet granular (DEM) module: case keys and run kinds.
#pragma once
#include <filesystem>
#include <string>

#include "common/registry.hpp"
#include "granular/material.hpp"

namespace fj::dem {
/// Declares the granular.* keys and the granular run kinds.
void register_module(Registry& r);
/// The material of the keys `<pre>density_kg_per_m3`, `<pre>youngs_modulus_Pa`, ... of a case or
/// a [[granular.materials]] entry (pre = "granular." for the case's one material).
Material material_from(const Record& r, const std::string& pre, const std::string& name);
/// Writes the log-log plot of a focusjet converge table (granular/plot_converge.py; kind
/// "impact": the granular.particles dt sweep, "jet": the granular.jet one); false if python3 with
/// matplotlib is not available (the table stays).
bool plot_converge(const std::filesystem::path& csv, const std::filesystem::path& png,
                   const std::string& kind);
}  // namespace fj::dem
