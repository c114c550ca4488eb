// twr-paper's figures: gnuplot runs in the output directory without a shell, so a directory
// whose name holds shell syntax (a quote, a ';') is used as it is.

#include "sim_world/plots.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sim_world/offline.hpp"

namespace twr::sim {
namespace {

namespace fs = std::filesystem;

TEST(PaperFigures, AnOutputDirectoryWithAQuoteAndASemicolonIsUsedAsItIs) {
  const fs::path base =
      fs::temp_directory_path() / ("twr_plots_test_" + std::to_string(::getpid()));
  fs::remove_all(base);
  // Through a shell, "cd '<dir>'" ends the quote at the name's ' and runs "touch ..." after ';'.
  const fs::path dir = base / "it's; touch injected";
  fs::create_directories(dir);
  {
    std::ofstream csv(dir / "paper_1a.csv");
    csv << kCsvHeader << "\n";
    for (int i = 0; i < 4; ++i) {
      const double t = 0.1 * i;
      csv << t << ",0,," << t << ",0,0,1,0,,,\n";
      csv << t << ",1,0," << t - 0.5 << ",0.5,0,1,0,-0.5,0.5," << 0.1 * i << "\n";
    }
  }
  ASSERT_NO_THROW(draw_figures(dir.string(), {{"paths.png", "paths", {"1a"}, true},
                                              {"errors.png", "errors", {"1a"}, false}}));
  EXPECT_GT(fs::file_size(dir / "paths.png"), 1000u);
  EXPECT_GT(fs::file_size(dir / "errors.png"), 1000u);
  EXPECT_FALSE(fs::exists(base / "injected"));
  EXPECT_FALSE(fs::exists("injected"));
  fs::remove_all(base);
}

}  // namespace
}  // namespace twr::sim
