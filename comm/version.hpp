#pragma once
// The Fast DDS a program runs on, for --version.

#include <string>

namespace twr::comm {

/// "Fast DDS <version> (<library file>; built with <header version>)": the version of the
/// libfastrtps shared library loaded into this process (from its file name), and the one of
/// the headers it was compiled with (FASTRTPS_VERSION_STR).
std::string fastdds_version();

}  // namespace twr::comm
