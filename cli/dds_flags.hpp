#pragma once
// --domain and --transport, shared by every DDS program.

#include <CLI/CLI.hpp>
#include <string>

namespace twr::cli {

struct DdsFlags {
  int domain = 0;
  std::string transport = "loopback";  ///< loopback | shm | udp-loopback | udp:<interface>
};

/// Adds --domain (0..232) and --transport. The domain defaults to $TWR_DOMAIN when set.
void add_dds_flags(CLI::App& app, DdsFlags& flags);

}  // namespace twr::cli
