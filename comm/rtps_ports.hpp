#pragma once
// The RTPS well-known UDP ports (DDS-RTPS 2.2, 9.6.1.1, with Fast DDS's defaults PB 7400,
// DG 250, PG 2, d1 10, d3 11): what a domain id and a count of participants per host
// need. Fast DDS refuses a participant whose ports pass 65535 ("Calculated port number
// is too high"), and UDP discovery probes the metatraffic port of every participant id
// below its peers range (--max-peers), so the range itself must fit.

namespace twr::comm {

inline constexpr int kRtpsPortBase = 7400;
inline constexpr int kRtpsDomainGain = 250;
inline constexpr int kRtpsParticipantGain = 2;
inline constexpr int kRtpsMetatrafficUnicastOffset = 10;  // d1
inline constexpr int kRtpsUserUnicastOffset = 11;         // d3
inline constexpr int kMaxUdpPort = 65535;
inline constexpr int kMaxDomain = 232;  // the largest domain whose multicast ports fit
inline constexpr int kFastDdsPeerRange = 32;  // maxInitialPeersRange in idl/qos_profiles.xml

/// The highest port that `participant_ids` ids (0 .. ids - 1) use on `domain`: the last
/// id's user unicast port.
constexpr int highest_rtps_port(int domain, int participant_ids) {
  return kRtpsPortBase + kRtpsDomainGain * domain + kRtpsUserUnicastOffset +
         kRtpsParticipantGain * (participant_ids - 1);
}

/// How many participant ids fit on `domain` (0 for a domain past kMaxDomain).
constexpr int max_participant_ids(int domain) {
  const int room = kMaxUdpPort - (kRtpsPortBase + kRtpsDomainGain * domain + kRtpsUserUnicastOffset);
  return room < 0 ? 0 : room / kRtpsParticipantGain + 1;
}

/// The largest domain on which `participant_ids` ids fit (-1: none does).
constexpr int max_domain_for(int participant_ids) {
  for (int d = kMaxDomain; d >= 0; --d) {
    if (max_participant_ids(d) >= participant_ids) return d;
  }
  return -1;
}

static_assert(highest_rtps_port(0, 1) == 7411, "participant 0 of domain 0: user unicast 7411");
static_assert(max_participant_ids(232) == 63, "domain 232 leaves room for 63 participant ids");
static_assert(max_domain_for(63) == 232 && max_domain_for(64) == 231);

}  // namespace twr::comm
