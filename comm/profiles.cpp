#include "comm/profiles.hpp"

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>

namespace twr::comm {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

std::filesystem::path profiles_path() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv(kProfilesEnvVar); env != nullptr && env[0] != '\0') {
    return env;
  }
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return kInstalledProfiles;
  const fs::path installed = self.parent_path().parent_path() / kInstalledProfiles;
  if (fs::exists(installed, ec)) return installed;
  // A program of the build tree: the source tree's file.
  const fs::path build = fs::weakly_canonical(TWR_BUILD_DIR, ec);
  const fs::path rel = self.lexically_relative(build);
  if (!ec && !rel.empty() && *rel.begin() != "..") return TWR_QOS_PROFILES_SOURCE;
  return installed;
}

void load_profiles(const std::filesystem::path& path) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error("twr::comm: QoS profiles file not found: '" + path.string() +
                             "' (set " + kProfilesEnvVar + " to the path of qos_profiles.xml)");
  }
  const std::string canonical = std::filesystem::weakly_canonical(path, ec).string();
  const std::lock_guard lock(mutex);
  if (loaded.count(canonical) != 0) {
    return;
  }
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(canonical) !=
      ReturnCode::RETCODE_OK) {
    throw std::runtime_error("twr::comm: Fast DDS rejected the QoS profiles file '" + canonical +
                             "'");
  }
  loaded.insert(canonical);
}

void load_profiles() { load_profiles(profiles_path()); }

}  // namespace twr::comm
