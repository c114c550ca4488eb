#pragma once
// Checks on the convoy's other received samples: the world's Roster (at the robots and
// the monitor) and a robot's TrackerStatus (at the monitor and the robot's own claim
// reader). Pure: no DDS, no clock. A sample with a fault is dropped by the caller and
// counted; nothing acts on it.

#include <twr.h>

#include <cstdint>
#include <string>
#include <string_view>

namespace twr::guard {

/// "" for a usable roster; else what is wrong, naming the field and value: dt not finite
/// and > 0; max_wheel_speed not > 0 (infinity: no limit); track_width not finite and > 0;
/// a robot's target below -1.
std::string roster_fault(const twr::Roster& roster);

/// "" for a usable status of the robot `topic_id`; else what is wrong: another id, a
/// target below -1, a non-finite figure (loop, hop, jitter, spacing).
std::string status_fault(const twr::TrackerStatus& status, std::uint32_t topic_id);

/// `text` with every byte outside printable ASCII (0x20-0x7e) replaced by '?': a received
/// string printed to a terminal can carry no escape sequence (ESC, CSI, BEL, CR, ...).
std::string printable(std::string_view text);

/// The sample with each of its strings made printable(), for whatever prints them (the
/// robots' logs, the monitor's dashboard, alerts and report).
void make_printable(twr::Roster& roster);
void make_printable(twr::TrackerStatus& status);
void make_printable(twr::WorldStatus& status);

}  // namespace twr::guard
