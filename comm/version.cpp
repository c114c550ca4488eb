#include "comm/version.hpp"

#include <dlfcn.h>
#include <fastrtps/config.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <filesystem>

namespace twr::comm {

std::string fastdds_version() {
  const std::string built = FASTRTPS_VERSION_STR;
  // The library file that holds a Fast DDS function, and its version from the name
  // (libfastrtps.so.2.9.1, through the symbolic links).
  Dl_info info{};
  const auto* symbol =
      reinterpret_cast<void*>(&eprosima::fastdds::dds::DomainParticipantFactory::get_instance);
  if (::dladdr(symbol, &info) == 0 || info.dli_fname == nullptr) {
    return "Fast DDS " + built + " (library not found; built with " + built + ")";
  }
  std::error_code ec;
  const std::filesystem::path file = std::filesystem::canonical(info.dli_fname, ec);
  const std::string name = ec ? std::string(info.dli_fname) : file.string();
  const auto so = name.rfind(".so.");
  const std::string running = so == std::string::npos ? built : name.substr(so + 4);
  return "Fast DDS " + running + " (" + name + "; built with " + built + ")";
}

}  // namespace twr::comm
