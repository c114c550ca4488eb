// twr-bench secure: what DDS Security costs in latency, measured on the hop benchmark's
// convoy (bench/README.md "secure").
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>

#include "bench/twr_bench/convoy.hpp"
#include "convoy_run.hpp"
#include "launch/programs.hpp"

namespace twr::bench {
using namespace detail;

namespace {

struct Mode {
  const char* name;
  std::vector<std::string> flags;
};

// Makes a PKI for one follower in the logs directory (`origin_auth`: make-pki's
// --origin-auth on or off); its path.
std::string make_pki(const Context& ctx, bool origin_auth) {
  const std::string dir = ctx.logs + (origin_auth ? "/pki" : "/pki-no-origin-auth");
  // Installed as twr-make-pki beside twr-bench; the source tree's script from the build tree.
  const std::string script = launch::find_program("twr-make-pki", TWR_MAKE_PKI);
  const std::string command = std::string("'") + script + "' --origin-auth " + (origin_auth ? "on" : "off") +
                              " --force '" + dir + "' 1 'twr-bench CA' >/dev/null";
  if (std::system(command.c_str()) != 0)
    throw std::runtime_error("scripts/make-pki failed: " + command);
  return dir;
}

}  // namespace

nlohmann::json run_secure(Context& ctx, const SecureOptions& o) {
  const auto wanted = [&](const std::string& name) {
    return o.modes.empty() || std::find(o.modes.begin(), o.modes.end(), name) != o.modes.end();
  };
  for (const std::string& m : o.modes) {
    if (m != "loopback" && m != "shm" && m != "secure" && m != "secure-udp" &&
        m != "secure-no-origin-auth")
      throw std::invalid_argument("twr-bench secure: --modes: unknown mode '" + m +
                                  "' (expected loopback, shm, secure, secure-udp, "
                                  "secure-no-origin-auth)");
  }
  if (!wanted("secure"))
    throw std::invalid_argument(
        "twr-bench secure: --modes must include secure (the ratios' numerator)");
  const std::string pki = o.pki.empty() ? make_pki(ctx, true) : o.pki;
  // "secure" is --secure on the default transport (data-sharing off under security: the
  // SHM transport carries the data); "secure-udp" the same over UDP on 127.0.0.1.
  std::vector<Mode> modes;
  for (Mode m :
       std::vector<Mode>{{"loopback", {}},
                         {"shm", {"--transport", "shm"}},
                         {"secure", {"--secure", pki}},
                         {"secure-udp", {"--secure", pki, "--transport", "udp-loopback"}}}) {
    if (wanted(m.name)) modes.push_back(std::move(m));
  }
  // Without --pki, also the PKI whose cmd and state submessages carry the common MAC only
  // (no receiver-specific MACs): what origin authentication costs.
  std::string pki_plain;
  if (o.pki.empty() && wanted("secure-no-origin-auth")) {
    pki_plain = make_pki(ctx, false);
    modes.push_back({"secure-no-origin-auth", {"--secure", pki_plain}});
  }
  // medians[rate][mode] of the follower's own state hop and the world's loop.
  std::map<int, std::map<std::string, std::vector<double>>> hop50, hop99, loop50, loop99, late, cpu;
  nlohmann::json runs = nlohmann::json::array();
  const int total = o.reps * static_cast<int>(o.rates.size() * modes.size());
  int done = 0;
  for (int rep = 1; rep <= o.reps; ++rep) {
    for (int rate : o.rates) {
      for (const Mode& m : modes) {
        ++done;
        progress("secure: " + rate_name(rate) + ", " + m.name + ", rep " + std::to_string(rep) +
                 " (" + std::to_string(done) + " of " + std::to_string(total) + ") ...");
        const HopRun r = run_hop_once(ctx, rate, o.duration_s, rep, m.flags, m.name);
        if (!r.error.empty()) {
          progress("secure: " + r.error);
        } else {
          hop50[rate][m.name].push_back(r.hop_p50);
          hop99[rate][m.name].push_back(r.hop_p99);
          loop50[rate][m.name].push_back(r.world.loop_p50_us);
          loop99[rate][m.name].push_back(r.world.loop_p99_us);
          late[rate][m.name].push_back(r.world.late);
          // Every process's CPU over the run (start, handshakes and discovery included), in
          // percent of one core per second of the run.
          cpu[rate][m.name].push_back(100.0 * r.cpu_s / o.duration_s);
        }
        runs.push_back({{"rate_hz", rate},
                        {"mode", m.name},
                        {"rep", rep},
                        {"domain", r.domain},
                        {"error", r.error},
                        {"own_hop_p50_us", jnum(r.hop_p50)},
                        {"own_hop_p99_us", jnum(r.hop_p99)},
                        {"loop_p50_us", r.world.loop_p50_us},
                        {"loop_p99_us", r.world.loop_p99_us},
                        {"late_steps", r.world.late},
                        {"steps", r.world.steps},
                        {"cpu_s", jnum(r.cpu_s)},
                        {"matched_s", jnum(r.world.matched_s.value_or(kNaN))},
                        {"load", r.load}});
      }
    }
  }
  Table t({"rate", "mode", "runs ok", "own hop p50 [us]", "p99", "loop p50 [us]", "p99",
           "late steps", "CPU [%]", "secure / mode: hop p50", "hop p99", "loop p50", "loop p99",
           "CPU"});
  nlohmann::json per_rate = nlohmann::json::array();
  for (int rate : o.rates) {
    nlohmann::json jm = nlohmann::json::object();
    const auto med = [&](auto& table, const char* mode) { return median(table[rate][mode]); };
    for (const Mode& m : modes) {
      const double h50 = med(hop50, m.name), h99 = med(hop99, m.name);
      const double l50 = med(loop50, m.name), l99 = med(loop99, m.name);
      const double lt = med(late, m.name), c = med(cpu, m.name);
      const double r[5] = {med(hop50, "secure") / h50, med(hop99, "secure") / h99,
                           med(loop50, "secure") / l50, med(loop99, "secure") / l99,
                           med(cpu, "secure") / c};
      t.row({rate_name(rate), m.name,
             std::to_string(hop50[rate][m.name].size()) + " of " + std::to_string(o.reps), fmt(h50),
             fmt(h99), fmt(l50), fmt(l99), fmt(lt), fmt(c), fmt(r[0], 2), fmt(r[1], 2),
             fmt(r[2], 2), fmt(r[3], 2), fmt(r[4], 2)});
      jm[m.name] = {{"own_hop_p50_us", jnum(h50)},
                    {"own_hop_p99_us", jnum(h99)},
                    {"loop_p50_us", jnum(l50)},
                    {"loop_p99_us", jnum(l99)},
                    {"late_steps", jnum(lt)},
                    {"cpu_percent", jnum(c)},
                    {"secure_over_this_cpu", jnum(r[4])},
                    {"secure_over_this_hop_p50", jnum(r[0])},
                    {"secure_over_this_hop_p99", jnum(r[1])},
                    {"secure_over_this_loop_p50", jnum(r[2])},
                    {"secure_over_this_loop_p99", jnum(r[3])}};
    }
    per_rate.push_back({{"rate_hz", rate}, {"median", jm}});
  }
  std::printf(
      "secure: the hop convoy (world, leader, 1 follower, monitor) with the default transport "
      "(loopback: data-sharing), with --transport shm (data-sharing off, as under security) and "
      "with --secure (PKI-DH, Access-Permissions, AES-GCM; discovery, metadata and data "
      "encrypted; cmd and state with receiver-specific MACs, and without them as "
      "secure-no-origin-auth unless --pki is given) on the default transport (its data over "
      "shared memory) and as secure-udp over UDP on 127.0.0.1, "
      "interleaved, %d rep(s), %g s each; medians; loop = the world's state stamp -> the command "
      "answering it; late steps = the world's steps without their answer in time; CPU = every "
      "process's user + system time over the run, %% of one core\n\n",
      o.reps, o.duration_s);
  t.print();
  return {{"reps", o.reps},
          {"duration_s", o.duration_s},
          {"pki", pki},
          {"pki_no_origin_auth", pki_plain},
          {"rates", per_rate},
          {"runs", runs}};
}

}  // namespace twr::bench
