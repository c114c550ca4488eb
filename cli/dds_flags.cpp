#include "cli/dds_flags.hpp"

namespace twr::cli {

void add_dds_flags(CLI::App& app, DdsFlags& f) {
  const std::string group = "DDS";
  app.add_option("--domain", f.domain, "DDS domain id (every process of a convoy uses the same)")
      ->envname("TWR_DOMAIN")
      ->check(CLI::Range(0, 232))
      ->capture_default_str()
      ->group(group);
  app.add_option("--transport", f.transport,
                 "loopback (default: UDP discovery on 127.0.0.1, state and commands by Fast DDS "
                 "data-sharing, the rest over shared memory), shm (shared-memory transport only), "
                 "udp-loopback (UDP on 127.0.0.1 only), lossy-udp:<pct> (UDP on 127.0.0.1 through Fast "
                 "DDS's test transport, dropping pct % of the RTPS data messages it sends), or udp:<interface> to reach other hosts")
      ->capture_default_str()
      ->group(group);
  app.add_option("--max-peers", f.max_peers,
                 "UDP discovery: participant ids probed per host (default 32, enough for 29 "
                 "robots; every process of a bigger convoy needs more, up to about 120)")
      ->check(CLI::Range(1u, 120u))
      ->group(group);
}

void add_loop_flags(CLI::App& app, LoopFlags& f) {
  const std::string group = "Control loop";
  app.add_option("--rate", f.rate,
                 "run the controller at this rate on the newest states [Hz] (real-time worlds; "
                 "default 0: answer every state)")
      ->check(CLI::Range(0.0, 10000.0))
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
