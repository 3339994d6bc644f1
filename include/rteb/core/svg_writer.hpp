#pragma once

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rteb/core/footprint.hpp"
#include "rteb/core/occupancy_grid.hpp"
#include "rteb/core/pose2.hpp"

namespace rteb {

/// A small SVG writer in world coordinates (metres, y up): it flips y and scales to pixels. For
/// pictures of maps, paths, bands and footprints in examples, tools and debugging; text is
/// escaped, so the output is well-formed XML.
class SvgWriter {
 public:
  /// The picture shows [x0, x0 + width] x [y0, y0 + height] metres at `px_per_m`.
  SvgWriter(double x0_m, double y0_m, double width_m, double height_m, double px_per_m = 20.0)
      : x0_(x0_m), y0_(y0_m), w_(width_m), h_(height_m), s_(px_per_m) {}

  /// Draws the cells in state `state` as merged horizontal runs (rectangles, or polygons when
  /// the grid's origin is rotated).
  void Cells(const OccupancyGrid& grid, CellState state, const std::string& fill, double opacity = 1.0) {
    const double r = grid.resolution();
    const bool rotated = grid.origin().theta() != 0.0;
    for (int y = 0; y < grid.height(); ++y) {
      int x = 0;
      while (x < grid.width()) {
        if (grid.At(x, y) != state) {
          ++x;
          continue;
        }
        int end = x;
        while (end < grid.width() && grid.At(end, y) == state) ++end;
        if (rotated) {
          body_ << "<polygon points=\"";
          for (const Eigen::Vector2d& corner : {Eigen::Vector2d(x, y), Eigen::Vector2d(end, y), Eigen::Vector2d(end, y + 1),
                                               Eigen::Vector2d(x, y + 1)}) {
            const Eigen::Vector2d p = grid.GridToWorld(corner);
            body_ << X(p.x()) << "," << Y(p.y()) << " ";
          }
          body_ << "\" fill=\"" << fill << "\" fill-opacity=\"" << opacity << "\"/>\n";
        } else {
          const Eigen::Vector2d a = grid.GridToWorld(Eigen::Vector2d(x, y + 1));
          body_ << "<rect x=\"" << X(a.x()) << "\" y=\"" << Y(a.y()) << "\" width=\"" << (end - x) * r * s_
                << "\" height=\"" << r * s_ << "\" fill=\"" << fill << "\" fill-opacity=\"" << opacity << "\"/>\n";
        }
        x = end;
      }
    }
  }
  void Polyline(const std::vector<Eigen::Vector2d>& pts, const std::string& stroke, double width_px,
                double opacity = 1.0, const std::string& dash = "") {
    if (pts.size() < 2) return;
    body_ << "<polyline fill=\"none\" stroke=\"" << stroke << "\" stroke-width=\"" << width_px
          << "\" stroke-opacity=\"" << opacity << "\"";
    if (!dash.empty()) body_ << " stroke-dasharray=\"" << dash << "\"";
    body_ << " points=\"";
    for (const auto& p : pts) body_ << X(p.x()) << "," << Y(p.y()) << " ";
    body_ << "\"/>\n";
  }
  void Line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const std::string& stroke, double width_px) {
    body_ << "<line x1=\"" << X(a.x()) << "\" y1=\"" << Y(a.y()) << "\" x2=\"" << X(b.x()) << "\" y2=\"" << Y(b.y())
          << "\" stroke=\"" << stroke << "\" stroke-width=\"" << width_px << "\"/>\n";
  }
  void Circle(const Eigen::Vector2d& c, double radius_m, const std::string& fill, const std::string& stroke = "none") {
    body_ << "<circle cx=\"" << X(c.x()) << "\" cy=\"" << Y(c.y()) << "\" r=\"" << radius_m * s_ << "\" fill=\""
          << fill << "\" stroke=\"" << stroke << "\"/>\n";
  }
  /// The footprint rectangle at a pose.
  void Body(const Footprint& fp, const Pose2& pose, const std::string& stroke, double width_px = 1.5) {
    const auto c = fp.Corners(pose);
    body_ << "<polygon fill=\"none\" stroke=\"" << stroke << "\" stroke-width=\"" << width_px << "\" points=\"";
    for (const auto& p : c) body_ << X(p.x()) << "," << Y(p.y()) << " ";
    body_ << "\"/>\n";
    Line(pose.position(), pose.Transform({fp.front_m, 0.0}), stroke, width_px);
  }
  void Text(const Eigen::Vector2d& at, const std::string& text, int size_px = 14, const std::string& fill = "#000") {
    body_ << "<text x=\"" << X(at.x()) << "\" y=\"" << Y(at.y()) << "\" font-family=\"sans-serif\" font-size=\""
          << size_px << "\" fill=\"" << fill << "\">" << Escape(text) << "</text>\n";
  }

  std::string str() const {
    std::ostringstream os;
    os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w_ * s_ << "\" height=\"" << h_ * s_
       << "\" viewBox=\"0 0 " << w_ * s_ << " " << h_ * s_ << "\">\n"
       << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n"
       << body_.str() << "</svg>\n";
    return os.str();
  }
  bool Save(const std::string& path) const {
    std::ofstream out(path, std::ios::trunc);
    out << str();
    return static_cast<bool>(out);
  }

  /// A colour from blue (t = 0) to red (t = 1).
  static std::string Ramp(double t) {
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    char buf[8];
    std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", static_cast<int>(255 * t), 60, static_cast<int>(255 * (1 - t)));
    return buf;
  }

 private:
  double X(double x) const { return (x - x0_) * s_; }
  double Y(double y) const { return (y0_ + h_ - y) * s_; }
  // Markup characters as entities; control characters that XML 1.0 forbids, and bytes that are
  // not well-formed UTF-8, as U+FFFD.
  static std::string Escape(const std::string& s) {
    static const char kReplacement[] = "\xEF\xBF\xBD";
    std::string out;
    std::size_t i = 0;
    while (i < s.size()) {
      const unsigned char c = static_cast<unsigned char>(s[i]);
      if (c < 0x80) {
        if (c == '<') out += "&lt;";
        else if (c == '>') out += "&gt;";
        else if (c == '&') out += "&amp;";
        else if (c == '"') out += "&quot;";
        else if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') out += kReplacement;
        else out += static_cast<char>(c);
        ++i;
        continue;
      }
      const std::size_t length = Utf8SequenceLength(s, i);
      if (length == 0) {
        out += kReplacement;
        ++i;
      } else {
        out.append(s, i, length);
        i += length;
      }
    }
    return out;
  }
  // The length of the well-formed UTF-8 sequence starting at s[i] (a byte >= 0x80), or 0:
  // no overlong forms, no surrogates, nothing above U+10FFFF.
  static std::size_t Utf8SequenceLength(const std::string& s, std::size_t i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    std::size_t length;
    unsigned char low = 0x80, high = 0xBF;  // the range of the second byte
    if (c >= 0xC2 && c <= 0xDF) {
      length = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      length = 3;
      if (c == 0xE0) low = 0xA0;
      if (c == 0xED) high = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      length = 4;
      if (c == 0xF0) low = 0x90;
      if (c == 0xF4) high = 0x8F;
    } else {
      return 0;
    }
    if (i + length > s.size()) return 0;
    for (std::size_t k = 1; k < length; ++k) {
      const unsigned char b = static_cast<unsigned char>(s[i + k]);
      if (b < (k == 1 ? low : 0x80) || b > (k == 1 ? high : 0xBF)) return 0;
    }
    return length;
  }

  double x0_, y0_, w_, h_, s_;
  std::ostringstream body_;
};

}  // namespace rteb
