#include "rteb/core/svg_writer.hpp"

#include <algorithm>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <tinyxml2.h>

namespace rteb {
namespace {

TEST(SvgWriter, ProducesWellFormedXml) {
  OccupancyGrid g(30, 20, 0.5);
  g.Set(3, 4, CellState::kOccupied);
  g.Set(4, 4, CellState::kOccupied);
  SvgWriter svg(0.0, 0.0, 15.0, 10.0);
  svg.Cells(g, CellState::kOccupied, "#333");
  svg.Polyline({{0, 0}, {1, 1}, {2, 0.5}}, SvgWriter::Ramp(0.3), 2.0);
  svg.Body(Footprint::Hunter2(), Pose2(5, 5, 0.3), "#0a0");
  svg.Circle({3, 3}, 0.5, "#f00");
  svg.Text({1, 9}, "a < b & c", 12);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(svg.str().c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const tinyxml2::XMLElement* root = doc.RootElement();
  ASSERT_NE(root, nullptr);
  EXPECT_STREQ(root->Name(), "svg");
  int rects = 0;
  for (auto* e = root->FirstChildElement("rect"); e; e = e->NextSiblingElement("rect")) ++rects;
  EXPECT_EQ(rects, 2);  // the background and one merged run of two cells
}

TEST(SvgWriter, TextWithControlBytesAndBadUtf8StaysWellFormed) {
  SvgWriter svg(0.0, 0.0, 10.0, 10.0);
  svg.Text({1, 1}, std::string("a\x01" "b\x1f\"q\" \xc3\xa9 \xff \xc3 \xed\xa0\x80 \xf0\x9f\x9a\x97"));
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(svg.str().c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const tinyxml2::XMLElement* text = doc.RootElement()->FirstChildElement("text");
  ASSERT_NE(text, nullptr);
  // Control bytes, the stray 0xff, the cut-off 0xc3 and the encoded surrogate become U+FFFD;
  // the valid two- and four-byte characters are kept.
  EXPECT_STREQ(text->GetText(),
               "a\xef\xbf\xbd" "b\xef\xbf\xbd\"q\" \xc3\xa9 \xef\xbf\xbd \xef\xbf\xbd "
               "\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd \xf0\x9f\x9a\x97");
}

TEST(SvgWriter, CellsOfARotatedGridAreDrawnWhereTheyLie) {
  // Two cells of 1 m, the origin turned by 90 degrees: cell (1, 0) covers x in [-1, 0], y in [1, 2].
  OccupancyGrid g(2, 1, 1.0, Pose2(0.0, 0.0, 1.5707963267948966));
  g.Set(1, 0, CellState::kOccupied);
  SvgWriter svg(-3.0, -3.0, 6.0, 6.0, 10.0);
  svg.Cells(g, CellState::kOccupied, "#333");
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(svg.str().c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const tinyxml2::XMLElement* polygon = doc.RootElement()->FirstChildElement("polygon");
  ASSERT_NE(polygon, nullptr);
  // Pixels: x = (x_m + 3) * 10, y = (3 - y_m) * 10, so the cell spans px x 20-30, y 10-20.
  double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
  std::istringstream points(polygon->Attribute("points"));
  double px, py;
  char comma;
  int corners = 0;
  while (points >> px >> comma >> py) {
    min_x = std::min(min_x, px), max_x = std::max(max_x, px);
    min_y = std::min(min_y, py), max_y = std::max(max_y, py);
    ++corners;
  }
  EXPECT_EQ(corners, 4);
  EXPECT_NEAR(min_x, 20.0, 1e-9);
  EXPECT_NEAR(max_x, 30.0, 1e-9);
  EXPECT_NEAR(min_y, 10.0, 1e-9);
  EXPECT_NEAR(max_y, 20.0, 1e-9);
}

}  // namespace
}  // namespace rteb
