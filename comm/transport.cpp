#include "comm/transport.hpp"

#include <stdexcept>

namespace twr::comm {

Transport parse_transport(std::string_view text) {
  if (text == "loopback") return Transport::loopback();
  if (text == "shm") return Transport::shm();
  if (text == "udp-loopback") return Transport::udp_loopback();
  constexpr std::string_view kPrefix = "udp:";
  if (text.substr(0, kPrefix.size()) == kPrefix && text.size() > kPrefix.size()) {
    return Transport::udp_interface(std::string(text.substr(kPrefix.size())));
  }
  throw std::invalid_argument("twr::comm: unknown transport '" + std::string(text) +
                              "' (expected loopback, shm, udp-loopback or udp:<interface>)");
}

std::string to_string(const Transport& transport) {
  switch (transport.kind) {
    case TransportKind::kLoopback:
      return "loopback";
    case TransportKind::kShm:
      return "shm";
    case TransportKind::kUdpLoopback:
      return "udp-loopback";
    case TransportKind::kUdpInterface:
      return "udp:" + transport.interface;
  }
  return "?";
}

const char* participant_profile(TransportKind kind) {
  switch (kind) {
    case TransportKind::kLoopback:
      return "twr-loopback";
    case TransportKind::kShm:
      return "twr-shm";
    case TransportKind::kUdpLoopback:
      return "twr-udp-loopback";
    case TransportKind::kUdpInterface:
      return "twr-udp-interface";
  }
  return "twr-loopback";
}

bool allows_data_sharing(TransportKind kind) { return kind == TransportKind::kLoopback; }

}  // namespace twr::comm
