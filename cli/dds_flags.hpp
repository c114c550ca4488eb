#pragma once
// --domain and --transport, shared by every DDS program.

#include <CLI/CLI.hpp>
#include <string>

namespace twr::cli {

struct DdsFlags {
  int domain = 0;
  std::string transport = "loopback";  ///< loopback | shm | udp-loopback | udp:<interface>
  unsigned max_peers = 0;  ///< UDP discovery: participant ids probed per host; 0 = the XML's 32
};

/// Adds --domain (0..232) and --transport. The domain defaults to $TWR_DOMAIN when set.
void add_dds_flags(CLI::App& app, DdsFlags& flags);

/// When a robot's controller runs.
struct LoopFlags {
  double rate = 0.0;                ///< [Hz]; 0 = answer every state
  std::string executor = "listener";  ///< listener | thread
};

/// Adds --rate and --executor.
void add_loop_flags(CLI::App& app, LoopFlags& flags);

}  // namespace twr::cli
