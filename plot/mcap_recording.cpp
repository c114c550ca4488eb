// An MCAP recording (twr-monitor --mcap) as a plot::Recording: one row per robot per
// world step, as the world's CSV has it: the state of step k (sim time, posture, speeds)
// and the errors of the robot's command that answered state k; targets from the roster.
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

#include "mcap/mcap.hpp"
#include "plot/recording.hpp"
#include "recording/cdr_view.hpp"

namespace twr::plot {

bool is_mcap_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[8] = {};
  in.read(head, 8);
  return in.gcount() == 8 && std::memcmp(head, mcap::kMagic, 8) == 0;
}

Recording read_mcap_recording(const std::string& path) {
  const mcap::File f = mcap::read_file(path);
  Recording rec;
  rec.path = path;
  rec.cut = f.cut;
  rec.skipped = f.skipped;
  enum Kind { kState, kCmd, kRoster, kOther };
  std::map<std::uint16_t, Kind> kinds;
  for (const auto& [id, ch] : f.channels) {
    const std::string& t = ch.topic;
    Kind k = kOther;
    if (t == "twr/roster") {
      k = kRoster;
    } else if (t.starts_with("twr/") && t.ends_with("/state")) {
      k = kState;
    } else if (t.starts_with("twr/") && t.ends_with("/cmd")) {
      k = kCmd;
    }
    if (k != kOther && ch.message_encoding != "cdr") {
      throw std::runtime_error(path + ": channel '" + t + "' has message encoding '" +
                               ch.message_encoding + "', expected 'cdr'");
    }
    kinds[id] = k;
  }
  struct Errors {
    double x_e, y_e, psi_e;
  };
  std::map<std::uint32_t, std::map<std::uint64_t, recording::StateView>> states;
  std::map<std::uint32_t, std::map<std::uint64_t, Errors>> errors;
  std::vector<std::uint32_t> order;  // roster order, then the order states first came
  std::map<std::uint32_t, int> targets;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const mcap::Message& m : f.messages) {
    const auto k = kinds.find(m.channel_id);
    if (k == kinds.end()) continue;
    if (k->second == kRoster) {
      if (auto r = recording::decode_roster(m.data)) {
        for (const auto& e : r->robots) {
          if (!targets.contains(e.id)) order.push_back(e.id);
          targets[e.id] = e.target;
        }
      }
    } else if (k->second == kState) {
      if (auto s = recording::decode_state(m.data)) states[s->id].try_emplace(s->seq, *s);
    } else if (k->second == kCmd) {
      if (auto c = recording::decode_command(m.data)) {
        errors[c->id][c->state_seq] =
            c->has_error ? Errors{c->x_e, c->y_e, c->psi_e} : Errors{nan, nan, nan};
      }
    }
  }
  for (const auto& [id, by_seq] : states) {
    if (!targets.contains(id)) order.push_back(id);
  }
  for (std::uint32_t id : order) {
    const auto st = states.find(id);
    if (st == states.end()) continue;
    RobotTrack track;
    track.id = static_cast<int>(id);
    track.target = targets.contains(id) ? targets[id] : -1;
    const auto& errs = errors[id];
    for (const auto& [seq, s] : st->second) {
      Errors e{nan, nan, nan};
      if (const auto it = errs.find(seq); it != errs.end() && track.target >= 0) e = it->second;
      track.samples.push_back({s.sim_time, s.x, s.y, s.psi, s.u, s.r, e.x_e, e.y_e, e.psi_e});
    }
    rec.robots.push_back(std::move(track));
  }
  if (rec.robots.empty()) {
    throw std::runtime_error(path + ": an MCAP file with no twr/<id>/state message" +
                             (f.cut.empty() ? std::string() : " (" + f.cut + ")"));
  }
  return rec;
}

}  // namespace twr::plot
