#include "rteb/core/map_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "rteb/core/file_io.hpp"

namespace rteb {
namespace {

// The folder part of a path ("" when there is none), with a trailing slash.
std::string FolderOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string ReplaceExtension(const std::string& path, const std::string& ext) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + ext;
  return path.substr(0, dot) + ext;
}

bool IsSpace(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

// A grey image as read from a PGM file, first row = top row.
struct GreyImage {
  int width = 0;
  int height = 0;
  int maxval = 0;
  std::vector<std::uint16_t> pixels;
};

// Reads PGM header tokens, skipping white space and '#' comments.
class PgmHeaderReader {
 public:
  explicit PgmHeaderReader(const std::string& data) : data_(data) {}

  enum class Token { kOk, kMissing, kTooLarge };

  // Reads an unsigned decimal integer, which must end at white space, a comment or the end of
  // the data (so "3.5" or "12ab" are not numbers); kTooLarge when it exceeds `max`.
  Token ReadUnsigned(long max, long* value) {
    SkipSpaceAndComments();
    if (pos_ >= data_.size() || !std::isdigit(static_cast<unsigned char>(data_[pos_]))) return Token::kMissing;
    long v = 0;
    bool too_large = false;
    while (pos_ < data_.size() && std::isdigit(static_cast<unsigned char>(data_[pos_]))) {
      if (!too_large) v = v * 10 + (data_[pos_] - '0');
      too_large = too_large || v > max;
      ++pos_;
    }
    if (pos_ < data_.size() && !IsSpace(data_[pos_]) && data_[pos_] != '#') return Token::kMissing;
    if (too_large) return Token::kTooLarge;
    *value = v;
    return Token::kOk;
  }
  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return data_.size() - pos_; }
  bool AtEnd() {
    SkipSpaceAndComments();
    return pos_ >= data_.size();
  }
  void Advance() { ++pos_; }

 private:
  void SkipSpaceAndComments() {
    while (pos_ < data_.size()) {
      const char c = data_[pos_];
      if (c == '#') {
        while (pos_ < data_.size() && data_[pos_] != '\n' && data_[pos_] != '\r') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else {
        break;
      }
    }
  }
  const std::string& data_;
  std::size_t pos_ = 0;
};

Result<GreyImage> ReadPgm(const std::string& path) {
  Result<std::string> file = ReadFile(path);
  if (!file) return Result<GreyImage>::Error("image: " + file.error());
  const std::string& data = file.value();
  auto fail = [&path](const std::string& what) { return Result<GreyImage>::Error("image '" + path + "': " + what); };
  if (data.size() < 3 || data[0] != 'P' || (data[1] != '5' && data[1] != '2') ||
      !(IsSpace(data[2]) || data[2] == '#'))
    return fail("not a PGM file (expected magic number P5 or P2); only PGM images are supported");
  const bool binary = data[1] == '5';
  PgmHeaderReader reader(data);
  reader.Advance();
  reader.Advance();
  using Token = PgmHeaderReader::Token;
  long width = 0, height = 0, maxval = 0;
  constexpr long kMaxSide = 1L << 20;
  if (reader.ReadUnsigned(kMaxSide, &width) != Token::kOk || reader.ReadUnsigned(kMaxSide, &height) != Token::kOk)
    return fail("bad or missing width/height in the PGM header");
  if (width <= 0 || height <= 0) return fail("width and height must be > 0");
  if (static_cast<std::size_t>(width) * static_cast<std::size_t>(height) > OccupancyGrid::kMaxCells)
    return fail("image too large (" + std::to_string(width) + " x " + std::to_string(height) + ")");
  if (reader.ReadUnsigned(65535, &maxval) != Token::kOk || maxval <= 0)
    return fail("bad or missing maxval in the PGM header (1..65535)");

  GreyImage img;
  img.width = static_cast<int>(width);
  img.height = static_cast<int>(height);
  img.maxval = static_cast<int>(maxval);
  const std::size_t count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const std::string size_text = std::to_string(width) + " x " + std::to_string(height);
  if (binary) {
    // Exactly one white-space byte separates the header from the raster. Bytes after the
    // raster are ignored, as netpbm and map_server do (map_saver ends its files with a newline).
    std::size_t pos = reader.pos();
    if (pos >= data.size() || !IsSpace(data[pos])) return fail("missing white space after the PGM header");
    ++pos;
    const std::size_t bytes_per_pixel = maxval > 255 ? 2 : 1;
    const std::size_t need = count * bytes_per_pixel;
    if (data.size() - pos < need)
      return fail("truncated raster: " + std::to_string(data.size() - pos) + " bytes, expected " +
                  std::to_string(need) + " for " + size_text);
    img.pixels.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      std::uint16_t v;
      if (bytes_per_pixel == 1) {
        v = static_cast<unsigned char>(data[pos + i]);
      } else {
        v = static_cast<std::uint16_t>((static_cast<unsigned char>(data[pos + 2 * i]) << 8) |
                                       static_cast<unsigned char>(data[pos + 2 * i + 1]));
      }
      if (v > maxval) return fail("pixel value " + std::to_string(v) + " exceeds maxval " + std::to_string(maxval));
      img.pixels[i] = v;
    }
  } else {
    // Each value takes at least one digit and one separator: a file too short for that is
    // rejected before the pixels are allocated.
    if (reader.remaining() < 2 * count - 1)
      return fail("truncated ASCII raster: " + std::to_string(reader.remaining()) + " bytes cannot hold " +
                  std::to_string(count) + " values for " + size_text);
    img.pixels.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      long v = 0;
      const Token t = reader.ReadUnsigned(65535, &v);
      if (t != Token::kOk) {
        const std::string where = " at pixel " + std::to_string(i) + " of " + std::to_string(count);
        return fail((t == Token::kTooLarge ? "pixel value over 65535" : "truncated or non-numeric ASCII raster") + where);
      }
      if (v > maxval) return fail("pixel value " + std::to_string(v) + " exceeds maxval " + std::to_string(maxval));
      img.pixels[i] = static_cast<std::uint16_t>(v);
    }
    if (!reader.AtEnd()) return fail("data after the last of the " + std::to_string(count) + " ASCII pixel values");
  }
  return Result<GreyImage>::Ok(std::move(img));
}

// Reads a finite double from a YAML scalar; false with a message on failure.
bool ReadNumber(const YAML::Node& node, const std::string& key, double* out, std::string* why) {
  if (!node.IsScalar()) {
    *why = "key '" + key + "' must be a number";
    return false;
  }
  try {
    *out = node.as<double>();
  } catch (const YAML::Exception&) {
    *why = "key '" + key + "' must be a number, got '" + node.Scalar() + "'";
    return false;
  }
  if (!std::isfinite(*out)) {
    *why = "key '" + key + "' must be finite, got '" + node.Scalar() + "'";
    return false;
  }
  return true;
}

}  // namespace

Result<OccupancyGrid> LoadRosMap(const std::string& yaml_path) {
  auto fail = [&yaml_path](const std::string& what) {
    return Result<OccupancyGrid>::Error("map '" + yaml_path + "': " + what);
  };
  Result<std::string> text = ReadFile(yaml_path);
  if (!text) return Result<OccupancyGrid>::Error("map: " + text.error());
  YAML::Node root;
  try {
    const std::vector<YAML::Node> documents = YAML::LoadAll(text.value());
    if (documents.size() > 1) return fail("holds " + std::to_string(documents.size()) + " YAML documents, expected one");
    if (!documents.empty()) root = documents.front();
  } catch (const YAML::Exception& e) {
    return fail(std::string("not valid YAML: ") + e.what());
  }
  if (!root.IsMap()) return fail("expected a YAML mapping with the keys image, resolution, origin");
  {
    // A misspelt optional key ("negat") would otherwise be ignored and its default used, and
    // of a repeated key yaml-cpp returns the first: both are errors.
    static const std::set<std::string> kKeys = {"image",           "resolution",  "origin", "negate",
                                                "occupied_thresh", "free_thresh", "mode"};
    std::set<std::string> seen;
    for (const auto& kv : root) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
      if (!kKeys.count(key))
        return fail("unknown key '" + key +
                    "' (the keys are image, resolution, origin, negate, occupied_thresh, free_thresh, mode)");
      if (!seen.insert(key).second) return fail("key '" + key + "' given twice");
    }
  }

  std::string why;
  for (const char* key : {"image", "resolution", "origin"}) {
    if (!root[key]) return fail(std::string("missing required key '") + key + "'");
  }
  if (!root["image"].IsScalar() || root["image"].Scalar().empty()) return fail("key 'image' must be a file name");
  std::string image = root["image"].Scalar();
  if (image[0] != '/') image = FolderOf(yaml_path) + image;

  double resolution = 0.0;
  if (!ReadNumber(root["resolution"], "resolution", &resolution, &why)) return fail(why);
  if (resolution <= 0.0) return fail("key 'resolution' must be > 0");

  const YAML::Node origin_node = root["origin"];
  if (!origin_node.IsSequence() || origin_node.size() != 3)
    return fail("key 'origin' must be a list of three numbers [x, y, yaw]");
  double origin[3];
  for (std::size_t i = 0; i < 3; ++i) {
    if (!ReadNumber(origin_node[i], "origin[" + std::to_string(i) + "]", &origin[i], &why)) return fail(why);
  }

  double negate = 0.0, occupied_thresh = 0.65, free_thresh = 0.196;
  if (root["negate"]) {
    if (!ReadNumber(root["negate"], "negate", &negate, &why)) return fail(why);
    if (negate != 0.0 && negate != 1.0) return fail("key 'negate' must be 0 or 1");
  }
  if (root["occupied_thresh"] && !ReadNumber(root["occupied_thresh"], "occupied_thresh", &occupied_thresh, &why))
    return fail(why);
  if (root["free_thresh"] && !ReadNumber(root["free_thresh"], "free_thresh", &free_thresh, &why)) return fail(why);
  if (occupied_thresh < 0.0 || occupied_thresh > 1.0) return fail("key 'occupied_thresh' must be in [0, 1]");
  if (free_thresh < 0.0 || free_thresh > 1.0) return fail("key 'free_thresh' must be in [0, 1]");
  if (free_thresh > occupied_thresh) return fail("key 'free_thresh' must not exceed 'occupied_thresh'");

  MapMode mode = MapMode::kTrinary;
  if (root["mode"]) {
    if (!root["mode"].IsScalar()) return fail("key 'mode' must be trinary, scale or raw");
    const std::string m = root["mode"].Scalar();
    if (m == "trinary") mode = MapMode::kTrinary;
    else if (m == "scale") mode = MapMode::kScale;
    else if (m == "raw") mode = MapMode::kRaw;
    else return fail("key 'mode' must be trinary, scale or raw, got '" + m + "'");
  }

  Result<GreyImage> img = ReadPgm(image);
  if (!img) return fail(img.error());
  const GreyImage& g = img.value();

  OccupancyGrid grid(g.width, g.height, resolution, Pose2(origin[0], origin[1], origin[2]));
  for (int row = 0; row < g.height; ++row) {
    const int y = g.height - 1 - row;  // the image's first row is the map's top
    for (int x = 0; x < g.width; ++x) {
      const double v = g.pixels[static_cast<std::size_t>(row) * g.width + x];
      CellState s;
      if (mode == MapMode::kRaw) {
        const double p = v / 100.0;
        s = v > 100.0 ? CellState::kUnknown
                      : (p > occupied_thresh ? CellState::kOccupied
                                             : (p < free_thresh ? CellState::kFree : CellState::kUnknown));
      } else {
        const double p = negate != 0.0 ? v / g.maxval : (g.maxval - v) / g.maxval;
        s = p > occupied_thresh ? CellState::kOccupied : (p < free_thresh ? CellState::kFree : CellState::kUnknown);
      }
      grid.Set(x, y, s);
    }
  }
  return Result<OccupancyGrid>::Ok(std::move(grid));
}

Status SaveRosMap(const OccupancyGrid& grid, const std::string& yaml_path) {
  if (grid.empty()) return Status::Error("SaveRosMap('" + yaml_path + "'): the grid is empty");
  const std::string pgm_path = ReplaceExtension(yaml_path, ".pgm");
  if (pgm_path == yaml_path)
    return Status::Error("SaveRosMap('" + yaml_path + "'): the YAML file's name must not end in .pgm, which is the image's");
  const std::string pgm_name = pgm_path.substr(pgm_path.find_last_of('/') == std::string::npos ? 0 : pgm_path.find_last_of('/') + 1);
  // The name double-quoted, so that any file name (with '#', ': ', '[' ...) reads back as itself.
  YAML::Emitter quoted_name;
  quoted_name << YAML::DoubleQuoted << pgm_name;

  std::string raster(grid.size(), '\0');
  for (int row = 0; row < grid.height(); ++row) {
    const int y = grid.height() - 1 - row;
    for (int x = 0; x < grid.width(); ++x) {
      unsigned char v = 205;
      switch (grid.At(x, y)) {
        case CellState::kFree: v = 254; break;
        case CellState::kOccupied: v = 0; break;
        case CellState::kUnknown: v = 205; break;
      }
      raster[static_cast<std::size_t>(row) * grid.width() + x] = static_cast<char>(v);
    }
  }
  {
    std::ofstream out(pgm_path, std::ios::binary | std::ios::trunc);
    if (!out) return Status::Error("SaveRosMap: cannot write image '" + pgm_path + "'");
    out << "P5\n# rteb map\n" << grid.width() << " " << grid.height() << "\n255\n";
    out.write(raster.data(), static_cast<std::streamsize>(raster.size()));
    if (!out) return Status::Error("SaveRosMap: error writing image '" + pgm_path + "'");
  }
  {
    std::ofstream out(yaml_path, std::ios::trunc);
    if (!out) return Status::Error("SaveRosMap: cannot write '" + yaml_path + "'");
    std::ostringstream os;
    os.precision(17);
    os << "image: " << quoted_name.c_str() << "\n"
       << "mode: trinary\n"
       << "resolution: " << grid.resolution() << "\n"
       << "origin: [" << grid.origin().x() << ", " << grid.origin().y() << ", " << grid.origin().theta() << "]\n"
       << "negate: 0\n"
       << "occupied_thresh: 0.65\n"
       << "free_thresh: 0.196\n";
    out << os.str();
    if (!out) return Status::Error("SaveRosMap: error writing '" + yaml_path + "'");
  }
  return Status::Ok();
}

Result<OccupancyGrid> LoadMap(const std::string& path, double moving_ai_resolution_m) {
  const std::string suffix = ".map";
  const bool moving_ai = path.size() >= suffix.size() &&
                         std::equal(suffix.begin(), suffix.end(), path.end() - suffix.size(), [](char a, char b) {
                           return a == std::tolower(static_cast<unsigned char>(b));
                         });
  return moving_ai ? LoadMovingAiMap(path, moving_ai_resolution_m) : LoadRosMap(path);
}

Result<OccupancyGrid> LoadMovingAiMap(const std::string& path, double resolution_m) {
  auto fail = [&path](const std::string& what) {
    return Result<OccupancyGrid>::Error("Moving AI map '" + path + "': " + what);
  };
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) return fail("resolution_m must be finite and > 0");
  Result<std::string> file = ReadFile(path);
  if (!file) return Result<OccupancyGrid>::Error("Moving AI map: " + file.error());
  const std::string& text = file.value();
  std::istringstream in(text);
  std::string word;
  long width = -1, height = -1;
  std::set<std::string> seen;
  // Header: "type octile", "height N", "width N" in any order, each once, then "map".
  while (true) {
    if (!(in >> word)) return fail("truncated header (expected 'type', 'height', 'width', 'map')");
    if (word == "map") break;
    std::string value;
    if (!(in >> value)) return fail("header key '" + word + "' has no value");
    if (word != "type" && word != "height" && word != "width") return fail("unknown header key '" + word + "'");
    if (!seen.insert(word).second) return fail("header key '" + word + "' given twice");
    if (word == "type") {
      if (value != "octile") return fail("header 'type' must be octile, got '" + value + "'");
    } else {
      long v = -1;
      try {
        std::size_t used = 0;
        v = std::stol(value, &used);
        if (used != value.size()) v = -1;
      } catch (const std::exception&) {
        v = -1;
      }
      if (v <= 0 || v > (1L << 20)) return fail("header '" + word + "' must be a positive integer, got '" + value + "'");
      (word == "height" ? height : width) = v;
    }
  }
  if (!seen.count("type")) return fail("missing header 'type'");
  if (width < 0 || height < 0) return fail("missing header 'width' or 'height'");
  if (static_cast<std::size_t>(width) * static_cast<std::size_t>(height) > OccupancyGrid::kMaxCells)
    return fail("map too large");

  std::string line;
  std::getline(in, line);  // the rest of the "map" line
  if (!std::all_of(line.begin(), line.end(), IsSpace)) return fail("text after 'map' on its line");
  // The rows need width + 1 bytes each but the last: a file too short for them is rejected
  // before the grid is allocated.
  const std::size_t rest = text.size() - std::min(text.size(), static_cast<std::size_t>(in.tellg()));
  const std::size_t need = static_cast<std::size_t>(height) * static_cast<std::size_t>(width + 1) - 1;
  if (rest < need)
    return fail("truncated: " + std::to_string(rest) + " bytes after the header, " + std::to_string(height) +
                " rows of " + std::to_string(width) + " need at least " + std::to_string(need));
  OccupancyGrid grid(static_cast<int>(width), static_cast<int>(height), resolution_m);
  for (long row = 0; row < height; ++row) {
    if (!std::getline(in, line)) return fail("truncated: " + std::to_string(row) + " rows, expected " + std::to_string(height));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (static_cast<long>(line.size()) != width)
      return fail("row " + std::to_string(row) + " has " + std::to_string(line.size()) + " characters, expected " +
                  std::to_string(width));
    const int y = static_cast<int>(height - 1 - row);
    for (long x = 0; x < width; ++x) {
      const char c = line[static_cast<std::size_t>(x)];
      CellState s;
      if (c == '.' || c == 'G' || c == 'S') s = CellState::kFree;
      else if (c == '@' || c == 'O' || c == 'T' || c == 'W') s = CellState::kOccupied;
      else
        return fail("row " + std::to_string(row) + " column " + std::to_string(x) + ": unknown terrain character (code " +
                    std::to_string(static_cast<int>(static_cast<unsigned char>(c))) + ")");
      grid.Set(static_cast<int>(x), y, s);
    }
  }
  const std::string tail((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!std::all_of(tail.begin(), tail.end(), IsSpace))
    return fail("text after the " + std::to_string(height) + " rows the header gives (is 'height' too small?)");
  return Result<OccupancyGrid>::Ok(std::move(grid));
}

}  // namespace rteb
