#include "robot/node_flags.hpp"

namespace twr::robot {

void add_node_flags(CLI::App& app, NodeFlags& f) {
  app.add_option("--start-timeout", f.start_timeout_s, "wait this long for the world's first state [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--silence-timeout", f.silence_timeout_s,
                 "with --on-world-lost exit: exit if states stop for this long [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--on-world-lost", f.on_world_lost,
                 "states stop: hold (zero command after 0.5 s, the status says why, wait for a "
                 "world) or exit (an error after --silence-timeout)")
      ->check(CLI::IsMember({"hold", "exit"}))
      ->capture_default_str();
  app.add_option("--on-world-restart", f.on_world_restart,
                 "a new world run after one was lost: resume, or stay stopped until SIGUSR1")
      ->check(CLI::IsMember({"resume", "stay"}))
      ->capture_default_str();
  app.add_option("--on-target-lost", f.on_target_lost,
                 "the target leaves the world (twr-sim --remove-after): hold, or retarget to the "
                 "robot it tracked (the world's roster names it)")
      ->check(CLI::IsMember({"hold", "retarget"}))
      ->capture_default_str();
  app.add_flag("--state-batch", f.state_batch,
               "read the world's states from twr/world/states (twr-sim --state-batch) instead "
               "of twr/<id>/state");
  cli::add_dds_flags(app, f.dds);
  cli::add_loop_flags(app, f.loop);
}

NodeConfig node_config(const NodeFlags& f, std::string process_name, std::uint32_t id) {
  NodeConfig node;
  protocol::LoopConfig& rules = node.loop;
  rules.process_name = std::move(process_name);
  rules.domain = f.dds.domain;
  rules.id = id;
  rules.start_timeout_s = f.start_timeout_s;
  rules.silence_timeout_s = f.silence_timeout_s;
  rules.world_lost = f.on_world_lost == "exit" ? protocol::LoopConfig::WorldLost::kExit
                                               : protocol::LoopConfig::WorldLost::kHold;
  rules.resume_on_new_world = f.on_world_restart == "resume";
  rules.retarget_on_lost = f.on_target_lost == "retarget";
  rules.rate_hz = f.loop.rate;
  if (f.state_batch && !f.dds.secure.empty()) {
    throw std::invalid_argument("--state-batch with --secure '" + f.dds.secure +
                                "': the security permissions grant states per robot topic "
                                "(twr/<id>/state), not twr/world/states");
  }
  node.state_batch = f.state_batch;
  node.transport = cli::transport(f.dds, id == 0 ? "leader" : "follower-" + std::to_string(id));
  node.executor = f.loop.executor == "thread" ? Executor::kThread : Executor::kListener;
  return node;
}

}  // namespace twr::robot
