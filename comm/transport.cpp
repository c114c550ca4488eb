#include "comm/transport.hpp"

#include <arpa/inet.h>

#include <charconv>
#include <filesystem>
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

bool allows_data_sharing(const Transport& transport) {
  return transport.kind == TransportKind::kLoopback && !transport.security.enabled();
}

bool is_security_bundle(const std::string& dir) {
  std::error_code ec;
  return std::filesystem::is_regular_file(std::filesystem::path(dir) / "cert.pem", ec);
}

std::string security_bundle(const Security& security) {
  if (is_security_bundle(security.dir)) return security.dir;
  if (security.identity.empty())
    throw std::invalid_argument("twr::comm: security needs an identity");
  return (std::filesystem::path(security.dir) / "bundles" / security.identity).string();
}

SecurityFiles security_files(const Security& security) {
  namespace fs = std::filesystem;
  const fs::path own = security_bundle(security);
  const auto existing = [](const fs::path& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      throw std::invalid_argument("twr::comm: security file '" + path.string() +
                                  "' not found (make the files with scripts/make-pki)");
    }
    return fs::absolute(path).lexically_normal().string();
  };
  std::error_code ec;
  if (!fs::is_directory(own, ec)) {
    throw std::invalid_argument("twr::comm: security bundle '" + own.string() +
                                "' not found (make the bundles with scripts/make-pki)");
  }
  SecurityFiles f;
  f.identity_ca = existing(own / "ca.pem");
  f.identity_certificate = existing(own / "cert.pem");
  f.private_key = existing(own / "key.pem");
  f.permissions_ca = f.identity_ca;
  f.governance = existing(own / "governance.p7s");
  f.permissions = existing(own / "permissions.p7s");
  return f;
}

std::optional<Ipv4Port> try_parse_ipv4_port(std::string_view text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string_view::npos) return std::nullopt;
  Ipv4Port out{std::string(text.substr(0, colon)), 0};
  in_addr parsed{};
  if (inet_pton(AF_INET, out.address.c_str(), &parsed) != 1) return std::nullopt;
  const std::string_view port = text.substr(colon + 1);
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), out.port);
  if (ec != std::errc{} || end != port.data() + port.size() || out.port < 1 || out.port > 65535) {
    return std::nullopt;
  }
  return out;
}

Ipv4Port parse_ipv4_port(std::string_view text) {
  if (auto parsed = try_parse_ipv4_port(text)) return *parsed;
  throw std::invalid_argument("twr::comm: '" + std::string(text) +
                              "' is not an IPv4 address and port (expected A.B.C.D:PORT)");
}

}  // namespace twr::comm
