#include "cli/dds_flags.hpp"

#include <filesystem>
#include <stdexcept>

#include "cli/exit_codes.hpp"
#include "comm/rtps_ports.hpp"

namespace twr::cli {

namespace {

// One process's bundle, or the directory of bundles, made by scripts/make-pki.
std::string check_security_dir(const std::string& dir) {
  std::error_code ec;
  if (!comm::is_security_bundle(dir) &&
      !std::filesystem::is_directory(std::filesystem::path(dir) / "bundles", ec)) {
    return "'" + dir +
           "' is neither a bundle (no cert.pem) nor a directory of bundles (no bundles/); make "
           "them with scripts/make-pki";
  }
  return {};
}

std::string check_ipv4_port(const std::string& text) {
  return comm::try_parse_ipv4_port(text) ? std::string() : "'" + text + "' is not A.B.C.D:PORT";
}

}  // namespace

void add_dds_flags(CLI::App& app, DdsFlags& f) {
  const std::string group = "DDS";
  app.add_option("--domain", f.domain, "DDS domain id (every process of a convoy uses the same)")
      ->envname("TWR_DOMAIN")
      ->check(CLI::Range(0, kMaxDomain))
      ->capture_default_str()
      ->group(group);
  app.add_option("--transport", f.transport,
                 "loopback (default: UDP discovery on 127.0.0.1, state and commands by Fast DDS "
                 "data-sharing, the rest over shared memory), shm (shared-memory transport only), "
                 "udp-loopback (UDP on 127.0.0.1 only), lossy-udp:<pct> (UDP on 127.0.0.1 through Fast "
                 "DDS's test transport, dropping each RTPS data message it sends with a chance of pct %), or udp:<interface> to reach other hosts")
      ->capture_default_str()
      ->group(group);
  app.add_option("--max-peers", f.max_peers,
                 "UDP discovery: participant ids probed per host (default 32, enough for 29 "
                 "robots; every process of a bigger convoy needs more, up to about 120)")
      ->check(CLI::Range(1u, 120u))
      ->group(group);
  app.add_flag("--multicast", f.multicast,
               "with --transport udp:<interface>: also discover by multicast (239.255.0.1) on "
               "that interface, for hosts on one LAN")
      ->group(group);
  app.add_option("--discovery-server", f.discovery_server,
                 "IPv4:PORT of a Fast DDS Discovery Server (fast-discovery-server -i 0 -l IP -p "
                 "PORT) to discover through, where there is no multicast")
      ->check(CLI::Validator(check_ipv4_port, "A.B.C.D:PORT"))
      ->group(group);
  app.add_option("--secure", f.secure,
                 "DDS Security (PKI-DH, Access-Permissions, AES-GCM-GMAC): this process's bundle "
                 "made by scripts/make-pki (DIR/cert.pem, key.pem, permissions.p7s, "
                 "governance.p7s, ca.pem), or the directory make-pki wrote, whose "
                 "bundles/<this process's name> is then used")
      ->check(CLI::Validator(check_security_dir, "DIR"))
      ->group(group);
  app.add_option("--identity", f.identity,
                 "with --secure OUT_DIR: use the bundle of this identity instead of the "
                 "process's own (world, leader, follower-<id>, monitor)")
      ->group(group);
  add_rt_flags(app, f.rt);
}

std::vector<std::string> dds_args(const DdsFlags& f) {
  const DdsFlags d;
  std::vector<std::string> a{"--domain", std::to_string(f.domain)};
  if (f.transport != d.transport) a.insert(a.end(), {"--transport", f.transport});
  if (f.max_peers != d.max_peers) a.insert(a.end(), {"--max-peers", std::to_string(f.max_peers)});
  if (f.multicast) a.push_back("--multicast");
  if (!f.discovery_server.empty()) a.insert(a.end(), {"--discovery-server", f.discovery_server});
  if (!f.secure.empty()) a.insert(a.end(), {"--secure", f.secure});
  if (!f.identity.empty()) a.insert(a.end(), {"--identity", f.identity});
  if (f.rt.rt_prio != d.rt.rt_prio) a.insert(a.end(), {"--rt-prio", std::to_string(f.rt.rt_prio)});
  if (!f.rt.cpus.empty()) a.insert(a.end(), {"--cpus", f.rt.cpus});
  if (f.rt.mlockall) a.push_back("--mlockall");
  return a;
}

comm::Transport transport(const DdsFlags& f, const std::string& own_identity) {
  comm::Transport t;
  try {
    t = comm::parse_transport(f.transport);
  } catch (const std::invalid_argument& e) {
    throw BadFlag("--transport " + f.transport + ": " + e.what());
  }
  t.max_initial_peers = f.max_peers;
  // Fast DDS refuses a participant whose probed ports pass 65535, deep inside its start.
  const int ids = f.max_peers == 0 ? comm::kFastDdsPeerRange : static_cast<int>(f.max_peers);
  if (ids > comm::max_participant_ids(f.domain)) {
    throw BadFlag("--max-peers " + std::to_string(ids) + " on --domain " + std::to_string(f.domain) +
                  ": participant ids up to " + std::to_string(ids - 1) + " need UDP port " +
                  std::to_string(comm::highest_rtps_port(f.domain, ids)) + ", past " +
                  std::to_string(comm::kMaxUdpPort) + "; domain " + std::to_string(f.domain) +
                  " holds at most " + std::to_string(comm::max_participant_ids(f.domain)) +
                  " ids, and the largest domain for " + std::to_string(ids) + " is " +
                  std::to_string(comm::max_domain_for(ids)));
  }
  if (f.multicast && t.kind != comm::TransportKind::kUdpInterface) {
    throw BadFlag("--multicast needs --transport udp:<interface> (got --transport " + f.transport +
                  ")");
  }
  t.multicast = f.multicast;
  if (!f.discovery_server.empty() && t.kind == comm::TransportKind::kShm) {
    throw BadFlag("--discovery-server " + f.discovery_server +
                  " needs a UDP transport (got --transport shm)");
  }
  t.discovery_server = f.discovery_server;
  if (!f.identity.empty() && f.secure.empty()) {
    throw BadFlag("--identity " + f.identity + " needs --secure DIR");
  }
  if (!f.identity.empty() && comm::is_security_bundle(f.secure)) {
    throw BadFlag("--identity " + f.identity + " needs --secure OUT_DIR (the directory of bundles); '" +
                  f.secure + "' is one bundle");
  }
  if (!f.secure.empty()) {
    t.security.dir = f.secure;
    t.security.identity = f.identity.empty() ? own_identity : f.identity;
    try {
      comm::security_files(t.security);
    } catch (const std::invalid_argument& e) {
      throw BadFlag("--secure " + f.secure + " (identity " + t.security.identity +
                    "): " + e.what());
    }
  }
  return t;
}

void add_loop_flags(CLI::App& app, LoopFlags& f) {
  const std::string group = "Control loop";
  app.add_option("--rate", f.rate,
                 "run the controller at this rate on the newest states [Hz] (real-time worlds; "
                 "default 0: answer every state)")
      ->check(CLI::Range(0.0, kMaxLoopRateHz))
      ->capture_default_str()
      ->group(group);
  app.add_option("--executor", f.executor,
                 "where the controller answers each state: on the DDS 'listener' thread, or a "
                 "'thread' of its own woken by the listener")
      ->check(CLI::IsMember({"listener", "thread"}))
      ->capture_default_str()
      ->group(group);
}

}  // namespace twr::cli
