#include "comm/transport.hpp"

#include <stdexcept>

namespace twr::comm {

Transport parse_transport(std::string_view text) {
  if (text == "loopback") return Transport::loopback();
  if (text == "shm") return Transport::shm();
  if (text == "udp-loopback") return Transport::udp_loopback();
  constexpr std::string_view kLossy = "lossy-udp:";
  if (text.substr(0, kLossy.size()) == kLossy) {
    const std::string pct(text.substr(kLossy.size()));
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(pct, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != pct.size() || v < 1 || v > 99) {
      throw std::invalid_argument("twr::comm: transport '" + std::string(text) +
                                  "': the loss after lossy-udp: must be a whole percentage 1..99");
    }
    Transport t = Transport::udp_loopback();
    t.drop_pct = static_cast<unsigned>(v);
    return t;
  }
  constexpr std::string_view kPrefix = "udp:";
  if (text.substr(0, kPrefix.size()) == kPrefix && text.size() > kPrefix.size()) {
    return Transport::udp_interface(std::string(text.substr(kPrefix.size())));
  }
  throw std::invalid_argument("twr::comm: unknown transport '" + std::string(text) +
                              "' (expected loopback, shm, udp-loopback, lossy-udp:<pct> or udp:<interface>)");
}

std::string to_string(const Transport& transport) {
  switch (transport.kind) {
    case TransportKind::kLoopback:
      return "loopback";
    case TransportKind::kShm:
      return "shm";
    case TransportKind::kUdpLoopback:
      return transport.drop_pct ? "lossy-udp:" + std::to_string(transport.drop_pct) : "udp-loopback";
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
