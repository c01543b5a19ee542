// What `focusjet check` says a liquid.jet case includes (liquid/jet/module.cpp): the bottom
// forcing decides between the instantaneous pressure impulse, the tube's deceleration over the
// impact and the compressible bottom history, and the contact line names its marker velocity.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "common/registry.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<fj::PhysicsItem> physics_of(const std::string& file,
                                        const std::vector<std::string>& sets = {}) {
  const fj::Case c =
      fj::load_case(fs::path(FOCUSJET_SOURCE_DIR) / file, sets, fj::registry().schema());
  return fj::registry().find("liquid.jet")->physics(c);
}

/// Whether the item whose name starts with `name` is included; fails the test if it is absent.
bool included(const std::vector<fj::PhysicsItem>& items, const std::string& name) {
  for (const auto& it : items)
    if (it.name.rfind(name, 0) == 0) return it.included;
  ADD_FAILURE() << "no physics item '" << name << "'";
  return false;
}

TEST(JetPhysicsList, TheBottomForcingDecidesWhatTheCaseIncludes) {
  const auto impulsive = physics_of("cases/liquid/jet.toml");
  EXPECT_TRUE(included(impulsive, "pressure impulse at the stop"));
  EXPECT_FALSE(included(impulsive, "the tube's deceleration over the impact"));
  EXPECT_FALSE(included(impulsive, "compressibility / cavitation"));
  const auto cav = physics_of("cases/liquid/jet_cavitation.toml");
  EXPECT_FALSE(included(cav, "pressure impulse at the stop"));
  EXPECT_TRUE(included(cav, "the tube's deceleration over the impact"));
  EXPECT_TRUE(included(cav, "compressibility / cavitation below the jet"));
  EXPECT_TRUE(included(cav, "cavitation check"));
  const auto pulse = physics_of("cases/liquid/jet.toml", {"jet.bottom_forcing=impact"});
  EXPECT_FALSE(included(pulse, "pressure impulse at the stop"));
  EXPECT_TRUE(included(pulse, "the tube's deceleration over the impact"));
  EXPECT_FALSE(included(pulse, "compressibility / cavitation"));
  for (const auto& it : cav)
    if (it.name.rfind("contact-line", 0) == 0) {
      EXPECT_NE(it.why.find("marker velocity"), std::string::npos) << it.why;
    }
}

}  // namespace
