#include "util/bounded_read.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

namespace linkfem {

std::string read_bounded(const std::string& path, size_t max_bytes, const SourceLoc& where) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(where, "'" + path + "' is a folder, expected a file");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw InputError(where, "cannot open '" + path + "': " + std::strerror(errno));
  const std::string raise = " (raise it with --max-input-mb N)";
  const bool regular = fs::is_regular_file(path, ec);
  if (regular) {
    const auto size = fs::file_size(path, ec);
    // In bytes: MiB rounded down read "0 MiB, over the limit of 0 MiB" for small limits.
    if (!ec && size > max_bytes)
      throw InputError(where, "'" + path + "' is " + std::to_string(size) + " bytes, over the input limit of " +
                                  std::to_string(max_bytes) + " bytes" + raise);
  }
  std::string text;
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f.get())) > 0) {
    text.append(buf, n);
    if (text.size() > max_bytes)  // a file that grows while read, or one that has no size
      throw InputError(where, "'" + path + "' " + (regular ? "grew past" : "is not a regular file and gave more than") +
                                  " the input limit of " + std::to_string(max_bytes) + " bytes" + raise);
  }
  if (std::ferror(f.get())) throw InputError(where, "cannot read '" + path + "': " + std::strerror(errno));
  return text;
}

}  // namespace linkfem
