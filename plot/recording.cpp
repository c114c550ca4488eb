#include "plot/recording.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "plot/csv.hpp"
#include "sim_world/offline.hpp"

namespace twr::plot {

Recording read_recording(const std::string& path) {
  if (is_mcap_file(path)) return read_mcap_recording(path);
  std::ifstream in = open_input(path);
  Recording rec;
  rec.path = path;
  std::string line;
  if (!std::getline(in, line))
    throw std::runtime_error(path + ": empty file, expected a world recording");
  const std::vector<std::string_view> header = split_fields(line);
  const std::vector<std::string_view> expected = split_fields(sim::kCsvHeader);
  const bool is_recording = header.size() >= expected.size() &&
                            std::equal(expected.begin(), expected.end(), header.begin());
  if (!is_recording) {
    throw std::runtime_error(path + ":1: not a world recording: expected a header beginning '" +
                             std::string(sim::kCsvHeader) +
                             "' (a real-time recording adds "
                             "answered_seq,late,braking), found '" +
                             join_fields(header) + "'");
  }
  for (std::size_t i = expected.size(); i < header.size(); ++i) {
    rec.extra_columns.emplace_back(header[i]);
  }

  // The real-time columns, where the header has them.
  auto column = [&](std::string_view name) -> std::ptrdiff_t {
    const auto it = std::find(header.begin() + static_cast<std::ptrdiff_t>(expected.size()),
                              header.end(), name);
    return it == header.end() ? -1 : it - header.begin();
  };
  const std::ptrdiff_t answered_col = column("answered_seq"), late_col = column("late"),
                       braking_col = column("braking");
  std::map<int, std::size_t> index;  // robot id -> rec.robots
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (in.eof()) {  // no end of line: the writer stopped mid-row
      if (!line.empty()) ++rec.cut_rows;
      break;
    }
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string_view> f = row_fields(line, header.size(), path, line_no);
    auto num = [&](std::size_t c) { return number_field(f[c], expected[c], path, line_no); };
    const long long id = integer_field(f[1], "robot", path, line_no, -2);
    if (id < 0 || id > 1'000'000) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) +
                               ": column 'robot' must be an id >= 0 (got '" + std::string(f[1]) +
                               "')");
    }
    const long long target = integer_field(f[2], "target", path, line_no, -1);
    auto [it, added] = index.try_emplace(static_cast<int>(id), rec.robots.size());
    if (added) rec.robots.push_back({static_cast<int>(id), static_cast<int>(target), {}});
    Sample s{num(0), num(3), num(4), num(5), num(6), num(7), num(8), num(9), num(10)};
    auto flag = [&](std::ptrdiff_t c, std::string_view name) {
      return c < 0 ? -1
                   : static_cast<int>(
                         integer_field(f[static_cast<std::size_t>(c)], name, path, line_no, -1));
    };
    if (answered_col >= 0) {
      s.answered_seq = integer_field(f[static_cast<std::size_t>(answered_col)], "answered_seq",
                                     path, line_no, -1);
    }
    s.late = flag(late_col, "late");
    s.braking = flag(braking_col, "braking");
    rec.robots[it->second].samples.push_back(s);
  }
  if (rec.robots.empty()) {
    throw std::runtime_error(
        path + ": a header but no rows" +
        (rec.cut_rows ? std::string(" (1 row cut at the end)") : std::string()));
  }
  return rec;
}

}  // namespace twr::plot
