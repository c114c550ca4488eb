// twr-design: region of attraction, gain design and tuning of the trackers (core only).
//   twr-design roa    sweeps initial errors, classifies them, prints fractions, draws maps
//   twr-design gains  prints K, the poles, dominance and criteria (30) of a LAS design
//   twr-design tune   searches (tau, zeta, omega_n) for the least IAE with a minimum ROA

#include <CLI/CLI.hpp>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "cli/version.hpp"
#include "comm/version.hpp"
#include "design/commands.hpp"

namespace {

constexpr int kBadInput = 2;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"twr-design: region of attraction and controller design for the TWR trackers"};
  twr::cli::add_version_flag(app, "twr-design", twr::comm::fastdds_version());
  app.require_subcommand(1);
  twr::design::RoaFlags roa;
  twr::design::GainsFlags gains;
  twr::design::TuneFlags tune;
  CLI::App* roa_cmd = twr::design::add_roa_command(app, roa);
  CLI::App* gains_cmd = twr::design::add_gains_command(app, gains);
  twr::design::add_tune_command(app, tune);
  const auto known = [&app](const std::string& name) {
    return !app.get_subcommands([&name](CLI::App* sub) { return sub->get_name() == name; }).empty();
  };
  if (argc > 1 && argv[1][0] != '-' && !known(argv[1])) {
    std::fprintf(stderr, "twr-design: unknown subcommand '%s' (valid: roa gains tune)\n", argv[1]);
    return kBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kBadInput;
  }
  const char* name = roa_cmd->parsed() ? "roa" : gains_cmd->parsed() ? "gains" : "tune";
  try {
    if (roa_cmd->parsed()) return twr::design::run_roa(roa);
    if (gains_cmd->parsed()) return twr::design::run_gains(gains);
    return twr::design::run_tune(tune);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "twr-design %s: error: %s\n", name, e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twr-design %s: error: %s\n", name, e.what());
    return 1;
  }
}
