#pragma once
// For the YAML fuzz targets: the loaders read files, so each input goes to one file of
// this process's own first.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace twr::fuzz {

/// The input as the file /tmp/twr-fuzz-<pid>.yaml, removed again when this goes away.
class InputFile {
 public:
  InputFile(const std::uint8_t* data, std::size_t size)
      : path_("/tmp/twr-fuzz-" + std::to_string(getpid()) + ".yaml") {
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    if (f == nullptr) __builtin_trap();
    if (size > 0 && std::fwrite(data, 1, size, f) != size) __builtin_trap();
    std::fclose(f);
  }
  ~InputFile() { std::remove(path_.c_str()); }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace twr::fuzz
