#include "metapg/env/mjcf_edit.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "metapg/core/error.h"

namespace metapg {
namespace {

TEST(MjcfEditTest, SetsOnlyTheNamedAttributeOfTheNamedElement) {
  std::string xml =
      "<a><geom name=\"x\" ipos=\"1\" pos=\"2\" size=\"3\"/>"
      "<geom name=\"y\" pos=\"4\"/></a>";
  SetMjcfAttribute(xml, "<geom name=\"x\"", "pos", "7 8");
  EXPECT_EQ(xml,
            "<a><geom name=\"x\" ipos=\"1\" pos=\"7 8\" size=\"3\"/>"
            "<geom name=\"y\" pos=\"4\"/></a>");
}

TEST(MjcfEditTest, ReachesTheFirstChildTagAfterAnAnchor) {
  std::string xml =
      "<geom mass=\"9\"/><default class=\"pole\">\n  <joint damping=\"1\"/>\n"
      "  <geom type=\"capsule\"\n    mass=\".1\"/>";
  SetMjcfAttribute(xml, "<default class=\"pole\">", "mass", "0.2", "geom");
  EXPECT_NE(xml.find("mass=\"0.2\""), std::string::npos);
  EXPECT_NE(xml.find("mass=\"9\""), std::string::npos);
}

TEST(MjcfEditTest, MissingElementOrAttributeThrows) {
  std::string xml = "<geom name=\"x\" pos=\"2\"/><body name=\"b\" size=\"1\"/>";
  EXPECT_THROW(SetMjcfAttribute(xml, "<geom name=\"z\"", "pos", "1"), InternalError);
  // size belongs to the next element, not this one.
  EXPECT_THROW(SetMjcfAttribute(xml, "<geom name=\"x\"", "size", "1"), InternalError);
}

TEST(MjcfEditTest, FormatExactRoundTrips) {
  for (double v : {0.1, 0.225, 0.7, 0.25 + 2 * 0.175, 3.0 / 10, 1.0 / 3}) {
    EXPECT_EQ(std::strtod(FormatExact(v).c_str(), nullptr), v) << FormatExact(v);
  }
}

}  // namespace
}  // namespace metapg
