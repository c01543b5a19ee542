// Unit tests of the typed case schema (common/schema.hpp).
#include "common/schema.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

fj::Schema make_schema() {
  fj::Schema s;
  s.string("run.kind", std::nullopt, {"a", "b"}, "kind");
  s.real("x.length_m", 1.0, fj::Range::positive(), "a length [m]");
  s.real("x.fraction", 0.5, fj::Range::closed(0, 1), "a fraction");
  s.integer("x.count", 3, fj::Range::closed(1, 10), "a count");
  s.boolean("x.flag", false, "a flag");
  s.reals("x.vec_m", std::vector<double>{0, 0, 0}, fj::Range::any(), 3, "a vector [m]");
  auto sub = std::make_shared<fj::Schema>(true);
  sub->real("radius_m", std::nullopt, fj::Range::positive(), "radius [m]");
  sub->reals("position_m", std::vector<double>{0, 0, 0}, fj::Range::any(), 3, "position [m]");
  s.table_array("x.items", sub, "items");
  return s;
}

std::string message_of(const std::string& text, std::vector<std::string> sets = {}) {
  const auto s = make_schema();
  try {
    fj::load_case_string(text, "t.toml", sets, s);
  } catch (const fj::CaseError& e) {
    return e.what();
  }
  return "";
}

TEST(Schema, DefaultsFilledAndUserValuesKept) {
  const auto s = make_schema();
  const auto c = fj::load_case_string("[run]\nkind = \"a\"\n[x]\nlength_m = 2\n", "t.toml", {}, s);
  EXPECT_EQ(c.real("x.length_m"), 2.0);  // an integer is accepted for a real
  EXPECT_TRUE(c.user_set("x.length_m"));
  EXPECT_EQ(c.real("x.fraction"), 0.5);
  EXPECT_FALSE(c.user_set("x.fraction"));
  EXPECT_EQ(c.integer("x.count"), 3);
  EXPECT_EQ(c.where("x.length_m").str(), "t.toml:4");
  EXPECT_TRUE(c.records("x.items").empty());
}

TEST(Schema, RangeEndsAreRespected) {
  EXPECT_EQ(message_of("[run]\nkind=\"a\"\n[x]\nfraction = 1.0\n"), "");
  EXPECT_EQ(message_of("[run]\nkind=\"a\"\n[x]\nfraction = 0\n"), "");
  EXPECT_NE(message_of("[run]\nkind=\"a\"\n[x]\nfraction = 1.0000001\n"), "");
  EXPECT_NE(message_of("[run]\nkind=\"a\"\n[x]\nlength_m = 0\n").find("> 0"), std::string::npos);
  EXPECT_NE(message_of("[run]\nkind=\"a\"\n[x]\ncount = 11\n").find("[1, 10]"), std::string::npos);
}

TEST(Schema, TableArraysValidateEachEntry) {
  const auto s = make_schema();
  const auto c = fj::load_case_string(
      "[run]\nkind=\"a\"\n[[x.items]]\nradius_m = 1e-3\nposition_m = [1, 2, 3]\n"
      "[[x.items]]\nradius_m = 2e-3\n",
      "t.toml", {}, s);
  ASSERT_EQ(c.records("x.items").size(), 2u);
  EXPECT_EQ(c.records("x.items")[0].reals("position_m")[2], 3.0);
  EXPECT_EQ(c.records("x.items")[1].reals("position_m")[0], 0.0);
  const auto m = message_of("[run]\nkind=\"a\"\n[[x.items]]\nposition_m = [1, 2, 3]\n");
  EXPECT_NE(m.find("missing required key 'x.items[0].radius_m'"), std::string::npos) << m;
  const auto m2 = message_of("[run]\nkind=\"a\"\n[[x.items]]\nradius_m = 1\nposition_m = [1, 2]\n");
  EXPECT_NE(m2.find("x.items[0].position_m"), std::string::npos) << m2;
  EXPECT_NE(m2.find("array of 3 numbers"), std::string::npos) << m2;
  const auto m3 = message_of("[run]\nkind=\"a\"\n[[x.items]]\nradius_m = 1\ncolour = 2\n");
  EXPECT_NE(m3.find("unknown key 'x.items[0].colour'"), std::string::npos) << m3;
}

TEST(Schema, OverridesAreTypedAndValidated) {
  const auto s = make_schema();
  const auto c = fj::load_case_string(
      "[run]\nkind=\"a\"\n", "t.toml",
      {"x.length_m=3e-3", "run.kind=b", "x.flag=true", "x.vec_m=[1,2,3]", "x.count=7"}, s);
  EXPECT_EQ(c.real("x.length_m"), 3e-3);
  EXPECT_EQ(c.str("run.kind"), "b");
  EXPECT_TRUE(c.boolean("x.flag"));
  EXPECT_EQ(c.reals("x.vec_m")[1], 2.0);
  EXPECT_EQ(c.integer("x.count"), 7);
  EXPECT_EQ(c.where("x.length_m").str(), "--set");
  EXPECT_NE(message_of("[run]\nkind=\"a\"\n", {"x.flag=yes"}).find("x.flag"), std::string::npos);
  EXPECT_NE(message_of("[run]\nkind=\"a\"\n", {"x.count=7.5"}).find("expected an integer"),
            std::string::npos);
  EXPECT_NE(message_of("[run]\nkind=\"a\"\n", {"x.length_m"}).find("expected section.key=value"),
            std::string::npos);
  EXPECT_NE(message_of("[run]\nkind=\"a\"\n", {"run.kind=c"}).find("not allowed"),
            std::string::npos);
}

TEST(Schema, ResolvedTomlRoundTrips) {
  const auto s = make_schema();
  const auto c = fj::load_case_string(
      "[run]\nkind=\"a\"\n[x]\nlength_m = 0.1\nvec_m = [1e-3, 0.3, -2]\n[[x.items]]\nradius_m = "
      "0.7\n",
      "t.toml", {}, s);
  const std::string text = c.to_toml();
  const auto c2 = fj::load_case_string(text, "resolved.toml", {}, s);
  // The same text except the header line: defaults stay defaults (written commented out), so a
  // key that only applies to another model is not "given" by the resolved file.
  auto strip = [](const std::string& t) { return t.substr(t.find('\n')); };
  EXPECT_EQ(strip(c2.to_toml()), strip(text));
  EXPECT_FALSE(c2.user_set("x.fraction"));
  EXPECT_NE(text.find("# fraction = 0.5"), std::string::npos) << text;
  EXPECT_EQ(c2.real("x.length_m"), 0.1);
  EXPECT_EQ(c2.reals("x.vec_m")[0], 1e-3);
  EXPECT_EQ(c2.records("x.items")[0].real("radius_m"), 0.7);
}

TEST(Schema, SubnormalNumbersRoundTrip) {
  const auto s = make_schema();
  const auto c =
      fj::load_case_string("[run]\nkind=\"a\"\n[x]\nlength_m = 1e-320\n", "t.toml", {}, s);
  const auto c2 = fj::load_case_string(c.to_toml(), "resolved.toml", {}, s);
  EXPECT_EQ(c2.real("x.length_m"), 1e-320);
  EXPECT_EQ(fj::toml_value(0.1), "0.1");
  EXPECT_EQ(fj::toml_value(3.0), "3.0");
  EXPECT_EQ(fj::toml_value(std::vector<double>{1e-3, 2}), "[0.001, 2.0]");
}

TEST(Schema, StringsWithControlCharactersRoundTrip) {
  fj::Schema s = make_schema();
  s.string("x.title", "", {}, "free text");
  const std::string title = std::string("two\nlines, a \"quote\", a \\ and a NUL:") + '\0' + "\t.";
  auto c = fj::load_case_string(
      "[run]\nkind=\"a\"\n[x]\ntitle = \"two\\nlines, a \\\"quote\\\", a "
      "\\\\ and a NUL:\\u0000\\t.\"\n",
      "t.toml", {}, s);
  ASSERT_EQ(c.str("x.title"), title);
  const std::string text = c.to_toml();
  EXPECT_EQ(text.find('\0'), std::string::npos);
  const auto c2 = fj::load_case_string(text, "resolved.toml", {}, s);
  EXPECT_EQ(c2.str("x.title"), title);
}

TEST(Schema, TheSameOverrideKeyTwiceIsRefused) {
  std::string m;
  try {
    fj::check_unique_overrides({"x.length_m=2", "x.count=4", "x.length_m = 3"});
  } catch (const fj::CaseError& e) {
    m = e.what();
  }
  EXPECT_NE(m.find("'x.length_m' given twice"), std::string::npos) << m;
  EXPECT_NE(m.find("x.length_m=2"), std::string::npos) << m;
}

TEST(Schema, DeclaringAKeyTwiceIsABug) {
  fj::Schema s;
  s.real("a.b", 1.0, fj::Range::any(), "");
  EXPECT_THROW(s.real("a.b", 1.0, fj::Range::any(), ""), std::logic_error);
  EXPECT_THROW(s.real("a.c", -1.0, fj::Range::positive(), ""), std::logic_error);
}

}  // namespace
