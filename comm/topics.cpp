#include "comm/topics.hpp"

namespace twr::comm {

std::string state_topic(std::uint32_t id) { return "twr/" + std::to_string(id) + "/state"; }
std::string cmd_topic(std::uint32_t id) { return "twr/" + std::to_string(id) + "/cmd"; }
std::string status_topic(std::uint32_t id) { return "twr/" + std::to_string(id) + "/status"; }
std::string state_batch_topic() { return "twr/world/states"; }
std::string roster_topic() { return "twr/roster"; }
std::string world_status_topic() { return "twr/world/status"; }

}  // namespace twr::comm
