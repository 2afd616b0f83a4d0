#include "core/Error.hpp"
#include "scene/Overrides.hpp"
#include "scene/TomlReader.hpp"

#include <gtest/gtest.h>

#include <functional>

namespace hf {
namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
} // namespace

TEST(TomlReader, OutOfRangeNamesFileLineKeyAndRange) {
  toml::table t =
      toml::parse(std::string_view("a = 1\nrestitution = 1.5\n"), std::string_view("x.toml"));
  TomlReader r(t, "contact.", "x.toml");
  EXPECT_EQ(error_of([&] {
              r.number("restitution", {0, 1, true, false});
            }),
            "x.toml:2: contact.restitution: 1.5 is out of range, allowed (0, 1]");
}

TEST(TomlReader, UnknownKeyIsRefused) {
  toml::table t = toml::parse(std::string_view("k_n = 1\nk_nn = 2\n"), std::string_view("x.toml"));
  TomlReader r(t, "contact.", "x.toml");
  r.number("k_n", Range::positive());
  EXPECT_EQ(error_of([&] { r.finish(); }), "x.toml:2: contact.k_nn: unknown key");
}

TEST(TomlReader, WrongTypeIsRefused) {
  toml::table t = toml::parse(std::string_view("k_n = \"stiff\"\n"), std::string_view("x.toml"));
  TomlReader r(t, "contact.", "x.toml");
  EXPECT_EQ(error_of([&] { r.number("k_n", Range::positive()); }),
            "x.toml:1: contact.k_n: expected a number, got string");
}

TEST(Overrides, SetsNestedAndIndexedKeys) {
  toml::table t = toml::parse("[contact]\nmu = 0.5\n[[walls]]\nnormal = [0, 0, 1]\n");
  apply_override(t, "contact.mu=0.25");
  apply_override(t, "walls.0.normal=[1, 0, 0]");
  apply_override(t, "scene.name=abc");
  EXPECT_DOUBLE_EQ(*t["contact"]["mu"].value<double>(), 0.25);
  EXPECT_DOUBLE_EQ(*t["walls"][0]["normal"][0].value<double>(), 1.0);
  EXPECT_EQ(*t["scene"]["name"].value<std::string>(), "abc");
  EXPECT_FALSE(error_of([&] { apply_override(t, "walls.normal=[1,0,0]"); }).empty());
  EXPECT_FALSE(error_of([&] { apply_override(t, "novalue"); }).empty());
}

// A value that is not TOML is taken as the string typed, quotes and all (it
// was re-parsed inside quotes, and a quote in it made an internal error).
TEST(Overrides, AValueWithQuotesIsTheStringTyped) {
  toml::table t = toml::parse("[scene]\nname = \"x\"\n");
  apply_override(t, R"(scene.name=a"b\c)");
  EXPECT_EQ(*t["scene"]["name"].value<std::string>(), R"(a"b\c)");
  apply_override(t, R"(scene.name="a)");
  EXPECT_EQ(*t["scene"]["name"].value<std::string>(), R"("a)");
}

} // namespace hf
