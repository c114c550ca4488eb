// profiles.hpp: locating and loading the one Fast DDS XML QoS profiles file.
//
// Search order: the environment variable TWR_QOS_PROFILES (if set and non-empty), else
// <prefix>/share/twr-convoy/qos_profiles.xml where <prefix> is the directory above the
// one holding this process's executable (/proc/self/exe: <prefix>/bin/twr-sim), else,
// for a program that runs from the build tree it was built in, the source tree's
// idl/qos_profiles.xml. Profile names: see the file's header.
#pragma once

#include <filesystem>

namespace twr::comm {

// The installed file, relative to the install prefix.
inline constexpr const char* kInstalledProfiles = "share/twr-convoy/qos_profiles.xml";

// The environment variable that overrides the profiles file path.
inline constexpr const char* kProfilesEnvVar = "TWR_QOS_PROFILES";

// The path that load_profiles() would load now (first candidate that is set; the
// env var wins even if the file it names does not exist, so a typo is reported).
// Never throws.
std::filesystem::path profiles_path();

// Loads `path` into Fast DDS's profile registry (once per path per process;
// thread-safe). Throws std::runtime_error naming the path if the file does not
// exist or Fast DDS rejects it.
void load_profiles(const std::filesystem::path& path);

// load_profiles(profiles_path()).
void load_profiles();

}  // namespace twr::comm
