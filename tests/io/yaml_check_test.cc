#include "io/yaml_check.h"

#include <gtest/gtest.h>

#include <string>

#include "io/errors.h"

namespace azt {
namespace {

// The InputError of `check` on the text (file "f.yaml"); fails the test
// when there is none.
template <typename Check>
InputError ErrorOf(const std::string& text, Check check) {
  const YAML::Node loaded = LoadYamlText(text, "f.yaml");
  const YAML::Node& root = loaded;
  const YamlCheck c("f.yaml");
  try {
    check(c, root);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "f.yaml");
    return e;
  }
  ADD_FAILURE() << "no error for\n" << text;
  return InputError("", 0, "");
}

TEST(YamlCheck, UnknownKeyListsTheAllowedOnesAtItsLineAndColumn) {
  const InputError e =
      ErrorOf("site:\n  latitude_deg: 47\n  hieght_m: 5\n",
              [](const YamlCheck& c, const YAML::Node& root) {
                c.CheckKeys(root["site"], "site", {"latitude_deg", "height_m"});
              });
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.column(), 3);
  EXPECT_EQ(std::string(e.what()),
            "f.yaml:3:3: unknown key 'hieght_m' in site; valid keys: "
            "latitude_deg, height_m");
}

TEST(YamlCheck, KnownKeysPass) {
  const YAML::Node loaded =
      LoadYamlText("site: {latitude_deg: 47, height_m: 5}\n", "f.yaml");
  const YAML::Node& root = loaded;
  const YamlCheck c("f.yaml");
  EXPECT_NO_THROW(
      c.CheckKeys(root["site"], "site", {"latitude_deg", "height_m"}));
  EXPECT_NO_THROW(c.CheckUniqueKeys(root, "the file"));
}

TEST(YamlCheck, DuplicateKeyNamesTheFirstLine) {
  // yaml-cpp keeps both entries; the layer refuses the second.
  const InputError e = ErrorOf("a: 1\nb: 2\na: 3\n",
                               [](const YamlCheck& c, const YAML::Node& root) {
                                 c.CheckKeys(root, "the file", {"a", "b"});
                               });
  EXPECT_EQ(std::string(e.what()),
            "f.yaml:3:1: key 'a' appears twice in the file (first at line 1)");
  // Also in a mapping of names, and in a flow mapping.
  const InputError n =
      ErrorOf("stations: {TOP: {}, BOTTOM: {}, TOP: {}}\n",
              [](const YamlCheck& c, const YAML::Node& root) {
                c.CheckUniqueKeys(root["stations"], "stations");
              });
  EXPECT_EQ(n.line(), 1);
  EXPECT_EQ(n.column(), 33);
  EXPECT_NE(n.message().find("key 'TOP' appears twice in stations"),
            std::string::npos)
      << n.what();
}

TEST(YamlCheck, WrongUnitIsNamed) {
  const InputError e = ErrorOf("TOP: {orientation_deg: 37}\n",
                               [](const YamlCheck& c, const YAML::Node& root) {
                                 c.CheckKeys(root["TOP"], "station TOP",
                                             {"orientation_gon", "sigma_mgon"});
                               });
  EXPECT_EQ(e.column(), 7);
  EXPECT_EQ(e.message(),
            "unknown key 'orientation_deg' in station TOP: wrong unit, "
            "orientation_gon (gon) expected; valid keys: orientation_gon, "
            "sigma_mgon");
  // A unit in the value.
  const InputError v = ErrorOf("hz_gon: 12.5 gon\n",
                               [](const YamlCheck& c, const YAML::Node& root) {
                                 c.Number(root["hz_gon"], "hz_gon");
                               });
  EXPECT_EQ(v.message(),
            "hz_gon: a number expected, got '12.5 gon' (the unit is in the "
            "key's name: write the number alone)");
  EXPECT_EQ(v.column(), 9);
}

TEST(YamlCheck, NumbersAreReadOneWay) {
  double v = 0.0;
  for (const char* good : {"1", "-2.5", "+3", "1e3", "0.001", ".5"}) {
    EXPECT_TRUE(ParseYamlNumber(good, &v)) << good;
  }
  EXPECT_TRUE(ParseYamlNumber("+3", &v));
  EXPECT_EQ(v, 3.0);
  for (const char* bad : {"", "abc", "1.5x", "inf", "nan", ".inf", "1,5",
                          "0x10", "+-1", " 1", "1 ", "1e999"}) {
    EXPECT_FALSE(ParseYamlNumber(bad, &v)) << bad;
  }
  const InputError e =
      ErrorOf("imu:\n  rate_hz: fast\n",
              [](const YamlCheck& c, const YAML::Node& root) {
                c.Number(root["imu"]["rate_hz"], "imu.rate_hz");
              });
  EXPECT_EQ(std::string(e.what()),
            "f.yaml:2:12: imu.rate_hz: a number expected, got 'fast'");
  const InputError list =
      ErrorOf("x: [1, 2]\n", [](const YamlCheck& c, const YAML::Node& root) {
        c.Number(root["x"], "x");
      });
  EXPECT_EQ(list.message(), "x: a number expected, got a list");
}

TEST(YamlCheck, RangesAreWrittenWithTheirUnit) {
  EXPECT_EQ(Range::HalfOpen(0, 400, "gon").Text(), "[0, 400) gon");
  EXPECT_EQ(Range::Above(0, "Hz").Text(), "(0, inf) Hz");
  EXPECT_EQ(Range::Closed(-1e8, 1e8, "m").Text(), "[-1e8, 1e8] m");
  EXPECT_TRUE(Range::HalfOpen(0, 400).Contains(0));
  EXPECT_FALSE(Range::HalfOpen(0, 400).Contains(400));
  EXPECT_FALSE(Range::Above(0).Contains(0));
  const InputError e =
      ErrorOf("o: 400\n", [](const YamlCheck& c, const YAML::Node& root) {
        c.NumberIn(root["o"], "o", Range::HalfOpen(0, 400, "gon"));
      });
  EXPECT_EQ(std::string(e.what()),
            "f.yaml:1:4: o: a value in [0, 400) gon expected, got 400");
  const YAML::Node ok = LoadYamlText("o: 399.99\n", "f.yaml");
  EXPECT_EQ(YamlCheck("f.yaml").NumberIn(ok["o"], "o",
                                         Range::HalfOpen(0, 400, "gon")),
            399.99);
}

TEST(YamlCheck, MissingKeyChoiceBoolInteger) {
  const InputError m = ErrorOf("imu: {rate_hz: 1}\n",
                               [](const YamlCheck& c, const YAML::Node& root) {
                                 c.Required(root["imu"], "arw", "imu");
                               });
  EXPECT_EQ(std::string(m.what()),
            "f.yaml:1:6: missing required key 'arw' in imu");
  const InputError ch = ErrorOf(
      "method: kalman\n", [](const YamlCheck& c, const YAML::Node& root) {
        c.Choice(root["method"], "method", {"euler1d", "euler3d", "batch"});
      });
  EXPECT_EQ(ch.message(),
            "method: euler1d, euler3d or batch expected, got 'kalman'");
  const InputError b =
      ErrorOf("white: maybe\n", [](const YamlCheck& c, const YAML::Node& root) {
        c.Bool(root["white"], "white");
      });
  EXPECT_EQ(b.message(), "white: true or false expected, got 'maybe'");
  const InputError i =
      ErrorOf("n: 2.5\n", [](const YamlCheck& c, const YAML::Node& root) {
        c.Integer(root["n"], "n", 1, 9);
      });
  EXPECT_EQ(i.message(), "n: a whole number expected, got 2.5");
  const YAML::Node ok =
      LoadYamlText("n: 3\nwhite: false\nm: batch\n", "f.yaml");
  const YamlCheck c("f.yaml");
  EXPECT_EQ(c.Integer(ok["n"], "n", 1, 9), 3);
  EXPECT_FALSE(c.Bool(ok["white"], "white"));
  EXPECT_EQ(c.Choice(ok["m"], "m", {"euler1d", "batch"}), "batch");
}

TEST(YamlCheck, SyntaxErrorsHaveLineAndColumn) {
  try {
    LoadYamlText("a: {b: 1\nc: 2\n", "f.yaml");
    ADD_FAILURE() << "no syntax error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "f.yaml");
    EXPECT_GE(e.line(), 1);
    EXPECT_GE(e.column(), 1);
    EXPECT_EQ(e.message().rfind("YAML syntax error: ", 0), 0u) << e.what();
  }
  EXPECT_THROW(LoadYamlFile("/nonexistent/x.yaml", "campaign file"),
               InputError);
}

}  // namespace
}  // namespace azt
