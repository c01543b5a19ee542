// focusjet: the registry of every module in this build. Each module declares its case keys and
// run kinds in its own register_module(); this is the one place that lists them.
#include "common/scene.hpp"
#include "coupling/study.hpp"
#include "coupling/sweep.hpp"
#include "granular/module.hpp"
#include "liquid/module.hpp"
#if __has_include("liquid/cavitation/module.hpp")
#include "liquid/cavitation/module.hpp"
#define FJ_HAVE_CAVITATION 1
#endif
#if __has_include("granular/protocol/module.hpp")
#include "granular/protocol/module.hpp"
#define FJ_HAVE_GRANULAR_JET 1
#endif
#if __has_include("granular/gas/module.hpp")
#include "granular/gas/module.hpp"
#define FJ_HAVE_GRANULAR_GAS 1
#endif
#if __has_include("liquid/jet/module.hpp")
#include "liquid/jet/module.hpp"
#define FJ_HAVE_JET 1
#endif

namespace fj {

namespace {

/// Lower bound of the memory of a DEM run of N lattice-filled grains: 4 kB per grain (measured
/// peak resident size of granular.jet: 19.7 MB at 800 grains, 36.9 MB at 4000, 5.4 kB per added
/// grain: state, neighbour lists, contact histories and wall slots).
void add_memory_estimates(Registry& r) {
  for (const char* kind : {"granular.jet", "granular.angle_of_repose"})
    if (r.find(kind))
      r.set_memory_estimate(kind, [](const Case& c) {
        return 4096.0 * static_cast<double>(c.integer("granular.n_particles"));
      });
}

}  // namespace

Registry& registry() {
  static Registry reg = [] {
    Registry r;
    register_scene_keys(r.schema());
    register_demo(r);
    register_sweep(r);
    coupling::register_study(r);
    liquid::register_module(r);
#ifdef FJ_HAVE_CAVITATION
    liquid::cavitation::register_module(r);
#endif
#ifdef FJ_HAVE_JET
    liquid::jet::register_module(r);
#endif
    granular::register_module(r);
#ifdef FJ_HAVE_GRANULAR_GAS  // (its granular.gas* keys next to the other granular.* keys)
    granular::gas::register_module(r);
#endif
#ifdef FJ_HAVE_GRANULAR_JET
    granular::protocol::register_module(r);
#endif
    add_memory_estimates(r);
    return r;
  }();
  return reg;
}

}  // namespace fj
