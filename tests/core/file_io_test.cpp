#include "rteb/core/file_io.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace rteb {
namespace {

const std::string kTmp = RTEB_TEST_TMP_DIR;

TEST(ReadFile, ReadsEveryByte) {
  const std::string path = kTmp + "/file_io_bytes.bin";
  std::string content = "a\r\nb";
  content += '\0';
  content += std::string(100000, 'x');  // more than one read buffer
  content += "\xff\n";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << content;
  }
  const Result<std::string> r = ReadFile(path);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r.value(), content);
  const Result<std::string> limited = ReadFile(path, 1000);
  ASSERT_FALSE(limited.ok());
  EXPECT_NE(limited.error().find("larger than the limit of 1000 bytes"), std::string::npos) << limited.error();
}

TEST(ReadFile, FailuresAreValuesNamingThePath) {
  const std::string missing = kTmp + "/file_io_missing.txt";
  const Result<std::string> a = ReadFile(missing);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.error(), "cannot open '" + missing + "': no such file");
  const std::string folder = kTmp + "/file_io_folder";
  std::filesystem::create_directories(folder);
  const Result<std::string> b = ReadFile(folder);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error(), "cannot open '" + folder + "': it is a directory");
  if (std::filesystem::exists("/dev/null")) {
    const Result<std::string> c = ReadFile("/dev/null");
    ASSERT_FALSE(c.ok());
    EXPECT_NE(c.error().find("not a regular file"), std::string::npos) << c.error();
  }
  const std::string empty = kTmp + "/file_io_empty.txt";
  std::ofstream(empty, std::ios::trunc).close();
  const Result<std::string> d = ReadFile(empty);
  ASSERT_TRUE(d.ok()) << d.error();
  EXPECT_TRUE(d.value().empty());
}

}  // namespace
}  // namespace rteb
