#include "rteb/core/svg_writer.hpp"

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

}  // namespace
}  // namespace rteb
