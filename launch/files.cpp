#include "launch/files.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace twr::launch {

std::string errno_text(int error) {
  return std::string(error != 0 ? std::strerror(error) : "write error") + " (errno " +
         std::to_string(error) + ")";
}

std::string write_whole_file(const std::string& path, const std::string& text) {
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "we");
  if (f == nullptr) return "cannot open '" + path + "' for writing: " + errno_text(errno);
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size() &&
                       std::fflush(f) == 0 && std::ferror(f) == 0;
  int error = written ? 0 : errno;
  if (std::fclose(f) != 0 && error == 0) error = errno != 0 ? errno : EIO;
  if (written && error == 0) return "";
  std::error_code ec;  // a cut file is no file (a device, /dev/full, stays)
  if (std::filesystem::is_regular_file(path, ec)) std::filesystem::remove(path, ec);
  return "writing '" + path + "' failed: " + errno_text(error);
}

}  // namespace twr::launch
