#include "rteb/core/file_io.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>

namespace rteb {

Result<std::string> ReadFile(const std::string& path, std::size_t max_bytes) {
  auto fail = [&path](const std::string& verb, const std::string& why) {
    return Result<std::string>::Error(verb + " '" + path + "': " + why);
  };
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return fail("cannot open", "no such file");
  if (std::filesystem::is_directory(status)) return fail("cannot open", "it is a directory");
  if (!std::filesystem::is_regular_file(status)) return fail("cannot open", "not a regular file");
  // C stdio rather than iostreams: libstdc++'s filebuf throws on a read error, and stdio
  // reports it through ferror/errno instead.
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) return fail("cannot open", std::strerror(errno));
  std::string data;
  char buffer[1 << 16];
  while (true) {
    const std::size_t got = std::fread(buffer, 1, sizeof(buffer), file.get());
    if (got > max_bytes - data.size())
      return fail("cannot read", "larger than the limit of " + std::to_string(max_bytes) + " bytes");
    data.append(buffer, got);
    if (got < sizeof(buffer)) break;
  }
  if (std::ferror(file.get())) return fail("cannot read", std::strerror(errno));
  return Result<std::string>::Ok(std::move(data));
}

}  // namespace rteb
