// haptel/sdk/input_bounds.hpp: the nesting of XML, JSON and YAML texts counted as their parsers would
// recurse (comments, CDATA, quoted text and self-closing elements told apart), and files over the size
// bound refused before they are read.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "haptel/sdk/input_bounds.hpp"

namespace sdk = haptel::sdk;

TEST(InputBounds, XmlNestingCountsElementsNotCommentsQuotesOrSelfClosingTags) {
  EXPECT_EQ(sdk::xml_nesting("<?xml version='1.0'?><robot/>"), 1);
  EXPECT_EQ(sdk::xml_nesting("<robot><link name='a'><visual><geometry><box size='1 1 1'/></geometry></visual>"
                             "</link></robot>"),
            5);
  EXPECT_EQ(sdk::xml_nesting("<a><!-- <b><c><d> --><b attr=\"x>y<z\"/></a>"), 2);
  EXPECT_EQ(sdk::xml_nesting("<a><![CDATA[<b><c><d>]]></a>"), 1);
  std::string deep;
  for (int i = 0; i < 1000; ++i) deep += "<x>";
  EXPECT_EQ(sdk::xml_nesting(deep), 1000);
  EXPECT_THROW(sdk::check_xml_nesting(deep, "deep.urdf"), sdk::InputBoundsError);
}

TEST(InputBounds, BracketNestingSkipsStringsAndYamlComments) {
  EXPECT_EQ(sdk::bracket_nesting(R"({"a": [1, {"b": "[[[[["}]})", false), 3);
  EXPECT_EQ(sdk::bracket_nesting("size: [1, 2]  # [[[[ not counted\npose: {xyz: [0, 0, 0]}\n", true), 2);
  EXPECT_EQ(sdk::bracket_nesting(std::string(500, '['), false), 500);
  EXPECT_THROW(sdk::check_json_nesting(std::string(500, '['), "x.json"), sdk::InputBoundsError);
  EXPECT_NO_THROW(sdk::check_json_nesting(R"({"a": [1, 2]})", "x.json"));
}

TEST(InputBounds, YamlBlockNestingIsBoundedByIndentation) {
  EXPECT_EQ(sdk::max_indent("a:\n  b:\n    c: 1\n"), 4u);
  std::string yaml;
  for (int i = 0; i < 300; ++i) yaml += std::string(static_cast<std::size_t>(i), ' ') + "k:\n";
  EXPECT_THROW(sdk::check_yaml_nesting(yaml, "deep.yaml"), sdk::InputBoundsError);
  EXPECT_NO_THROW(sdk::check_yaml_nesting("run:\n  seed: 1\n", "ok.yaml"));
}

TEST(InputBounds, AFileOverTheSizeBoundIsRefusedNamingIt) {
  const std::string path = std::filesystem::temp_directory_path() / ("haptel_bounds_" + std::to_string(::getpid()));
  std::ofstream(path) << std::string(2000, 'x');
  EXPECT_EQ(sdk::read_text_file(path).size(), 2000u);
  try {
    sdk::read_text_file(path, 1000);
    FAIL() << "accepted";
  } catch (const sdk::InputBoundsError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": 2000 bytes, more than the 1000"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW(sdk::read_text_file(path), sdk::InputBoundsError);
}
