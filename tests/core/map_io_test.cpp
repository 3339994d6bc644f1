#include "rteb/core/map_io.hpp"

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace rteb {
namespace {

const std::string kMrpb = std::string(RTEB_DATA_DIR) + "/maps/mrpb";
const std::string kTmp = RTEB_TEST_TMP_DIR;

std::string TmpPath(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return kTmp + "/map_io_" + info->name() + "_" + name;
}

void WriteFile(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << content;
}

// A valid 4 x 3 P5 image: top row free, middle occupied/unknown, bottom free.
std::string SmallPgm() {
  std::string raster = {char(254), char(254), char(254), char(254),  //
                        char(0),   char(205), char(0),   char(254),  //
                        char(254), char(254), char(254), char(0)};
  return "P5\n# test\n4 3\n255\n" + raster;
}

std::string WriteMap(const std::string& yaml_body, const std::string& pgm = SmallPgm()) {
  const std::string yaml = TmpPath("map.yaml");
  WriteFile(TmpPath("map.pgm"), pgm);
  WriteFile(yaml, yaml_body);
  return yaml;
}

const char* kGoodYaml = "image: PLACEHOLDER\nresolution: 0.5\norigin: [1.0, -2.0, 0.0]\nnegate: 0\n"
                        "occupied_thresh: 0.65\nfree_thresh: 0.196\n";

std::string GoodYaml() {
  std::string y = kGoodYaml;
  const std::string name = TmpPath("map.pgm").substr(kTmp.size() + 1);
  y.replace(y.find("PLACEHOLDER"), 11, name);
  return y;
}

// The error message must name the file and contain `what`.
void ExpectError(const Result<OccupancyGrid>& r, const std::string& file, const std::string& what) {
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find(file), std::string::npos) << r.error();
  EXPECT_NE(r.error().find(what), std::string::npos) << "expected '" << what << "' in: " << r.error();
}

TEST(LoadRosMap, MrpbTrackHasTheDocumentedShape) {
  const Result<OccupancyGrid> r = LoadRosMap(kMrpb + "/track/map.yaml");
  ASSERT_TRUE(r.ok()) << r.error();
  const OccupancyGrid& g = r.value();
  EXPECT_EQ(g.width(), 380);
  EXPECT_EQ(g.height(), 380);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.1);
  EXPECT_DOUBLE_EQ(g.origin().x(), -19.0);
  EXPECT_DOUBLE_EQ(g.origin().y(), -19.0);
  EXPECT_DOUBLE_EQ(g.origin().theta(), 0.0);
  EXPECT_GT(g.Count(CellState::kOccupied), 1000u);
  EXPECT_GT(g.Count(CellState::kFree), 1000u);
  // The benchmark's start pose lies in free space.
  const CellIndex start = g.WorldToCell({-6.202, 4.519});
  ASSERT_TRUE(g.InBounds(start));
  EXPECT_EQ(g.At(start), CellState::kFree);
}

TEST(LoadRosMap, EveryMrpbMapLoadsAndRoundTrips) {
  for (const char* name : {"maze", "narrow_graph", "office01add", "office02", "office02_partially_unknown", "room02",
                           "shopping_mall", "shopping_mall_partially_unknown", "track"}) {
    const Result<OccupancyGrid> r = LoadRosMap(kMrpb + "/" + name + "/map.yaml");
    ASSERT_TRUE(r.ok()) << r.error();
    const std::string out = TmpPath(std::string(name) + ".yaml");
    const Status s = SaveRosMap(r.value(), out);
    ASSERT_TRUE(s.ok()) << s.message();
    const Result<OccupancyGrid> back = LoadRosMap(out);
    ASSERT_TRUE(back.ok()) << back.error();
    EXPECT_TRUE(back.value() == r.value()) << name;
  }
}

TEST(LoadRosMap, BottomRowFirstAndThresholds) {
  const Result<OccupancyGrid> r = LoadRosMap(WriteMap(GoodYaml()));
  ASSERT_TRUE(r.ok()) << r.error();
  const OccupancyGrid& g = r.value();
  EXPECT_EQ(g.width(), 4);
  EXPECT_EQ(g.height(), 3);
  EXPECT_EQ(g.At(3, 0), CellState::kOccupied);  // the image's last row is the map's row 0
  EXPECT_EQ(g.At(0, 1), CellState::kOccupied);
  EXPECT_EQ(g.At(1, 1), CellState::kUnknown);
  EXPECT_EQ(g.At(0, 2), CellState::kFree);
  EXPECT_DOUBLE_EQ(g.origin().x(), 1.0);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.5);
}

TEST(LoadRosMap, NegateInvertsAndRawModeUsesValues) {
  std::string negated = GoodYaml();
  negated.replace(negated.find("negate: 0"), 9, "negate: 1");
  const Result<OccupancyGrid> neg = LoadRosMap(WriteMap(negated));
  ASSERT_TRUE(neg.ok()) << neg.error();
  EXPECT_EQ(neg.value().At(3, 0), CellState::kFree);
  EXPECT_EQ(neg.value().At(0, 2), CellState::kOccupied);

  std::string raw_pgm = "P2\n3 1\n255\n0 100 255\n";
  const Result<OccupancyGrid> raw = LoadRosMap(WriteMap(GoodYaml() + "mode: raw\n", raw_pgm));
  ASSERT_TRUE(raw.ok()) << raw.error();
  EXPECT_EQ(raw.value().At(0, 0), CellState::kFree);
  EXPECT_EQ(raw.value().At(1, 0), CellState::kOccupied);
  EXPECT_EQ(raw.value().At(2, 0), CellState::kUnknown);
}

TEST(LoadRosMap, SixteenBitAndAsciiImages) {
  std::string pgm16 = "P5\n2 1\n65535\n";
  pgm16 += std::string{char(0xff), char(0xff), char(0x00), char(0x00)};
  const Result<OccupancyGrid> r16 = LoadRosMap(WriteMap(GoodYaml(), pgm16));
  ASSERT_TRUE(r16.ok()) << r16.error();
  EXPECT_EQ(r16.value().At(0, 0), CellState::kFree);
  EXPECT_EQ(r16.value().At(1, 0), CellState::kOccupied);
}

TEST(LoadRosMap, MissingFile) {
  const std::string path = TmpPath("does_not_exist.yaml");
  ExpectError(LoadRosMap(path), path, "cannot open");
}

TEST(LoadRosMap, NotYaml) {
  const std::string yaml = WriteMap("image: [unclosed\n");
  ExpectError(LoadRosMap(yaml), yaml, "not valid YAML");
  const std::string scalar = WriteMap("just a string\n");
  ExpectError(LoadRosMap(scalar), scalar, "mapping");
}

TEST(LoadRosMap, MissingKeys) {
  for (const char* key : {"image", "resolution", "origin"}) {
    std::string y = GoodYaml();
    const auto at = y.find(std::string(key) + ":");
    y.erase(at, y.find('\n', at) - at + 1);
    const std::string yaml = WriteMap(y);
    ExpectError(LoadRosMap(yaml), yaml, std::string("missing required key '") + key + "'");
  }
}

TEST(LoadRosMap, WrongTypes) {
  auto with = [](const std::string& key, const std::string& value) {
    std::string y = GoodYaml();
    const auto at = y.find(key + ":");
    const auto end = y.find('\n', at);
    y.replace(at, end - at, key + ": " + value);
    return y;
  };
  std::string yaml = WriteMap(with("resolution", "fine"));
  ExpectError(LoadRosMap(yaml), yaml, "'resolution' must be a number");
  yaml = WriteMap(with("resolution", "[1, 2]"));
  ExpectError(LoadRosMap(yaml), yaml, "'resolution' must be a number");
  yaml = WriteMap(with("resolution", "-0.1"));
  ExpectError(LoadRosMap(yaml), yaml, "'resolution' must be > 0");
  yaml = WriteMap(with("origin", "[1.0, 2.0]"));
  ExpectError(LoadRosMap(yaml), yaml, "'origin' must be a list of three numbers");
  yaml = WriteMap(with("origin", "[1.0, north, 0.0]"));
  ExpectError(LoadRosMap(yaml), yaml, "origin[1]");
  yaml = WriteMap(with("negate", "2"));
  ExpectError(LoadRosMap(yaml), yaml, "'negate' must be 0 or 1");
  yaml = WriteMap(with("occupied_thresh", "1.5"));
  ExpectError(LoadRosMap(yaml), yaml, "'occupied_thresh' must be in [0, 1]");
  yaml = WriteMap(with("free_thresh", "0.9"));
  ExpectError(LoadRosMap(yaml), yaml, "'free_thresh' must not exceed");
  yaml = WriteMap(GoodYaml() + "mode: fancy\n");
  ExpectError(LoadRosMap(yaml), yaml, "'mode' must be trinary, scale or raw");
  yaml = WriteMap(with("image", "[a, b]"));
  ExpectError(LoadRosMap(yaml), yaml, "'image' must be a file name");
}

TEST(LoadRosMap, NonFiniteNumbers) {
  for (const char* bad : {".nan", ".inf", "-.inf"}) {
    std::string y = GoodYaml();
    y.replace(y.find("0.5"), 3, bad);
    const std::string yaml = WriteMap(y);
    ExpectError(LoadRosMap(yaml), yaml, "'resolution' must be finite");
    std::string y2 = GoodYaml();
    y2.replace(y2.find("1.0,"), 3, bad);
    const std::string yaml2 = WriteMap(y2);
    ExpectError(LoadRosMap(yaml2), yaml2, "'origin[0]' must be finite");
  }
}

TEST(LoadRosMap, MissingImage) {
  std::string y = GoodYaml();
  y.replace(y.find("image: ") + 7, y.find('\n') - 7, "nowhere.pgm");
  const std::string yaml = WriteMap(y);
  ExpectError(LoadRosMap(yaml), yaml, "image: cannot open");
  ExpectError(LoadRosMap(yaml), yaml, "nowhere.pgm");
}

TEST(LoadRosMap, TruncatedImage) {
  const std::string full = SmallPgm();
  const std::string yaml = WriteMap(GoodYaml(), full.substr(0, full.size() - 3));
  ExpectError(LoadRosMap(yaml), yaml, "truncated raster");
  const std::string header_only = WriteMap(GoodYaml(), "P5\n4 ");
  ExpectError(LoadRosMap(header_only), header_only, "width/height");
}

TEST(LoadRosMap, WrongDimensions) {
  // Header claims more pixels than the raster holds.
  std::string pgm = SmallPgm();
  pgm.replace(pgm.find("4 3"), 3, "4 9");
  std::string yaml = WriteMap(GoodYaml(), pgm);
  ExpectError(LoadRosMap(yaml), yaml, "expected 36");
  yaml = WriteMap(GoodYaml(), "P5\n0 3\n255\n");
  ExpectError(LoadRosMap(yaml), yaml, "must be > 0");
  yaml = WriteMap(GoodYaml(), "P5\n1000000 1000000\n255\n");
  ExpectError(LoadRosMap(yaml), yaml, "too large");
  yaml = WriteMap(GoodYaml(), "P2\n2 2\n255\n1 2 3\n");
  ExpectError(LoadRosMap(yaml), yaml, "truncated or non-numeric ASCII raster");
  yaml = WriteMap(GoodYaml(), "P2\n2 1\n100\n1 200\n");
  ExpectError(LoadRosMap(yaml), yaml, "exceeds maxval");
}

TEST(LoadRosMap, BinaryGarbageNeverCrashes) {
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 300);
  int failures = 0;
  for (int i = 0; i < 300; ++i) {
    std::string garbage(static_cast<std::size_t>(len(rng)), '\0');
    for (char& c : garbage) c = static_cast<char>(byte(rng));
    if (i % 2 == 0 && garbage.size() > 2) garbage.replace(0, 2, "P5");  // get past the magic number
    const std::string yaml = WriteMap(GoodYaml(), garbage);
    const Result<OccupancyGrid> r = LoadRosMap(yaml);
    if (!r.ok()) {
      ++failures;
      EXPECT_NE(r.error().find(yaml), std::string::npos);
    }
    // YAML garbage too.
    const std::string yaml2 = WriteMap(garbage);
    const Result<OccupancyGrid> r2 = LoadRosMap(yaml2);
    EXPECT_FALSE(r2.ok());
  }
  EXPECT_GT(failures, 250);
  const std::string not_pgm = WriteMap(GoodYaml(), "\x89PNG\r\n\x1a\n");
  ExpectError(LoadRosMap(not_pgm), not_pgm, "only PGM images are supported");
}

TEST(LoadRosMap, DirectoriesAreErrorsNotExceptions) {
  const std::string folder = TmpPath("folder.yaml");
  std::filesystem::create_directories(folder);
  ExpectError(LoadRosMap(folder), folder, "it is a directory");
  // An image key naming a folder (a typo such as "image: .").
  const std::string yaml = WriteMap("image: .\nresolution: 0.5\norigin: [0, 0, 0]\n");
  ExpectError(LoadRosMap(yaml), yaml, "it is a directory");
}

TEST(LoadRosMap, UnknownRepeatedKeysAndExtraDocumentsAreErrors) {
  std::string y = GoodYaml();
  ExpectError(LoadRosMap(WriteMap(y + "negat: 1\n")), "map.yaml", "unknown key 'negat'");
  ExpectError(LoadRosMap(WriteMap(y + "resolution: 0.05\n")), "map.yaml", "key 'resolution' given twice");
  ExpectError(LoadRosMap(WriteMap(y + "---\n" + y)), "map.yaml", "holds 2 YAML documents");
  const Result<OccupancyGrid> with_mode = LoadRosMap(WriteMap(y + "mode: trinary\n"));
  EXPECT_TRUE(with_mode.ok()) << with_mode.error();
}

TEST(LoadRosMap, RasterMustMatchTheHeaderExactly) {
  // Binary: bytes after the raster are ignored (map_saver ends its files with a newline).
  const Result<OccupancyGrid> trailing = LoadRosMap(WriteMap(GoodYaml(), SmallPgm() + "\n"));
  ASSERT_TRUE(trailing.ok()) << trailing.error();
  // ASCII: a number must end at white space, and nothing may follow the last pixel.
  ExpectError(LoadRosMap(WriteMap(GoodYaml(), "P2\n2 1\n255\n0 3.5\n")), "map.yaml", "at pixel 1");
  ExpectError(LoadRosMap(WriteMap(GoodYaml(), "P2\n3 1\n255\n254 0 254 77\n")), "map.yaml", "data after the last");
  ExpectError(LoadRosMap(WriteMap(GoodYaml(), "P2\n2 1\n255\n0 70000\n")), "map.yaml", "over 65535 at pixel 1");
  ExpectError(LoadRosMap(WriteMap(GoodYaml(), "P53 2\n255\n123456\n")), "map.yaml", "only PGM images");
  ExpectError(LoadRosMap(WriteMap(GoodYaml(), "P5\n4x 3\n255\n")), "map.yaml", "width/height");
  // Comments and any white space between ASCII values are fine.
  const Result<OccupancyGrid> ascii = LoadRosMap(WriteMap(GoodYaml(), "P2 # c\n2 1\n255\n0\n\t254  \n# end\n"));
  ASSERT_TRUE(ascii.ok()) << ascii.error();
  EXPECT_EQ(ascii.value().At(0, 0), CellState::kOccupied);
  EXPECT_EQ(ascii.value().At(1, 0), CellState::kFree);
}

TEST(LoadRosMap, HugeHeaderOnTinyFileFailsBeforeAllocating) {
  // 16384 x 16384 16-bit pixels would be 512 MB; the check comes before any allocation.
  std::string tiny = "P5\n16384 16384\n65535\n";
  tiny += std::string(2, '\0');
  ExpectError(LoadRosMap(WriteMap(GoodYaml(), tiny)), "map.yaml", "truncated raster: 2 bytes");
  ExpectError(LoadRosMap(WriteMap(GoodYaml(), "P2\n16384 16384\n255\n0 0 0\n")), "map.yaml",
              "truncated ASCII raster");
}

TEST(SaveRosMap, RejectsEmptyAndUnwritable) {
  EXPECT_FALSE(SaveRosMap(OccupancyGrid(), TmpPath("empty.yaml")).ok());
  const Status s = SaveRosMap(OccupancyGrid(3, 3, 0.1), kTmp + "/no/such/folder/map.yaml");
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("cannot write"), std::string::npos);
}

TEST(SaveRosMap, AnyFileNameRoundTrips) {
  OccupancyGrid g(3, 2, 0.1, Pose2(1.0, 2.0, 0.5));
  g.Set(2, 1, CellState::kOccupied);
  g.Set(0, 0, CellState::kUnknown);
  for (const std::string name : {"map #1", "[m]", "{m}", "@m", "%m", "*m", "&m", "!m", "m: x", "- m", "'m", "|m",
                                 ">m", "m\"q", "m\\b", "ünïcode"}) {
    const std::string path = TmpPath(name + ".yaml");
    ASSERT_TRUE(SaveRosMap(g, path).ok()) << name;
    const Result<OccupancyGrid> back = LoadRosMap(path);
    ASSERT_TRUE(back.ok()) << name << ": " << back.error();
    EXPECT_TRUE(back.value() == g) << name;
  }
}

TEST(SaveRosMap, RefusesAYamlPathThatIsTheImagePath) {
  const std::string path = TmpPath("x.pgm");
  const Status s = SaveRosMap(OccupancyGrid(3, 3, 0.1), path);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("must not end in .pgm"), std::string::npos) << s.message();
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(SaveRosMap, RandomGridsRoundTrip) {
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> state(0, 2), side(1, 60);
  for (int i = 0; i < 20; ++i) {
    OccupancyGrid g(side(rng), side(rng), 0.05 + 0.01 * i, Pose2(-3.25 + i, 7.5, 0.25 * i));
    for (auto& c : g.mutable_cells()) c = static_cast<CellState>(state(rng));
    const std::string path = TmpPath("random" + std::to_string(i) + ".yaml");
    ASSERT_TRUE(SaveRosMap(g, path).ok());
    const Result<OccupancyGrid> back = LoadRosMap(path);
    ASSERT_TRUE(back.ok()) << back.error();
    EXPECT_TRUE(back.value() == g);
  }
}

TEST(LoadMovingAiMap, ReadsTopRowFirst) {
  const std::string path = TmpPath("a.map");
  WriteFile(path, "type octile\nheight 3\nwidth 4\nmap\n@...\n.TW.\n..GS\n");
  const Result<OccupancyGrid> r = LoadMovingAiMap(path, 0.25);
  ASSERT_TRUE(r.ok()) << r.error();
  const OccupancyGrid& g = r.value();
  EXPECT_EQ(g.width(), 4);
  EXPECT_EQ(g.height(), 3);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.25);
  EXPECT_EQ(g.At(0, 2), CellState::kOccupied);
  EXPECT_EQ(g.At(1, 1), CellState::kOccupied);
  EXPECT_EQ(g.At(2, 1), CellState::kOccupied);
  EXPECT_EQ(g.At(3, 0), CellState::kFree);
  EXPECT_EQ(g.Count(CellState::kOccupied), 3u);
}

TEST(LoadMap, PicksTheFormatByTheFileName) {
  const std::string moving_ai = TmpPath("pick.map");
  WriteFile(moving_ai, "type octile\nheight 1\nwidth 2\nmap\n.@\n");
  const Result<OccupancyGrid> a = LoadMap(moving_ai, 0.5);
  ASSERT_TRUE(a.ok()) << a.error();
  EXPECT_DOUBLE_EQ(a.value().resolution(), 0.5);
  EXPECT_EQ(a.value().At(1, 0), CellState::kOccupied);
  OccupancyGrid g(3, 2, 0.05);
  g.Set(2, 1, CellState::kOccupied);
  const std::string ros = TmpPath("pick.yaml");
  ASSERT_TRUE(SaveRosMap(g, ros).ok());
  const Result<OccupancyGrid> b = LoadMap(ros);
  ASSERT_TRUE(b.ok()) << b.error();
  EXPECT_TRUE(b.value() == g);
  // A missing .map file is reported by the Moving AI reader, whatever the suffix's case.
  ExpectError(LoadMap(TmpPath("none.map")), "none.map", "Moving AI map");
  ExpectError(LoadMap(TmpPath("none.MAP")), "none.MAP", "Moving AI map");
}

TEST(LoadMovingAiMap, Errors) {
  auto check = [](const std::string& content, const std::string& what) {
    const std::string path = TmpPath("bad.map");
    WriteFile(path, content);
    ExpectError(LoadMovingAiMap(path), path, what);
  };
  check("type octile\nheight 2\nwidth 2\nmap\n..\n", "truncated");
  check("type octile\nheight 2\nwidth 2\nmap\n..\n...\n", "row 1 has 3 characters, expected 2");
  check("type octile\nheight x\nwidth 2\nmap\n", "'height' must be a positive integer");
  check("type octile\nwidth 2\nmap\n..\n", "missing header 'width' or 'height'");
  check("height 1\nwidth 2\nmap\n..\n", "missing header 'type'");
  check("type octile\nheight 1\nwidth 2\nmap\n.?\n", "unknown terrain character");
  check("type octile\nheight 1\ndepth 2\nmap\n", "unknown header key 'depth'");
  check("", "truncated header");
  check("type octile\nheight 1\nwidth 2\nmap\n..\nextra\n...\n", "text after the 1 rows");
  check("type octile\nheight 1\nheight 2\nwidth 2\nmap\n..\n", "header key 'height' given twice");
  check("type foo\nheight 1\nwidth 2\nmap\n..\n", "'type' must be octile");
  check("type octile\nheight 1\nwidth 2\nmap extra\n..\n", "text after 'map'");
  check("type octile\nheight 16384\nwidth 16384\nmap\n", "truncated: 0 bytes after the header");
  const std::string folder = TmpPath("folder.map");
  std::filesystem::create_directories(folder);
  ExpectError(LoadMovingAiMap(folder), folder, "it is a directory");
  ExpectError(LoadMovingAiMap(TmpPath("none.map")), "none.map", "cannot open");
  const std::string path = TmpPath("ok.map");
  WriteFile(path, "type octile\nheight 1\nwidth 1\nmap\n.\n");
  ExpectError(LoadMovingAiMap(path, 0.0), path, "resolution_m");
}

}  // namespace
}  // namespace rteb
