#include "plot/csv.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace twr::plot {
namespace {

[[noreturn]] void not_a_number(std::string_view field, std::string_view name,
                               const std::string& path, std::size_t line, const char* what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": column '" + std::string(name) +
                           "' is not " + what + " (got '" + std::string(field) + "')");
}

}  // namespace

std::vector<std::string_view> split_fields(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(line.substr(start));
      return fields;
    }
    fields.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

std::string join_fields(const std::vector<std::string_view>& fields) {
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) out += ',';
    out += fields[i];
  }
  return out;
}

std::ifstream open_input(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    const int err = errno;
    throw std::runtime_error("cannot open " + path + ": " +
                             (err ? std::strerror(err) : "unreadable"));
  }
  return in;
}

double number_field(std::string_view field, std::string_view name, const std::string& path,
                    std::size_t line) {
  if (field.empty()) return std::numeric_limits<double>::quiet_NaN();
  double v = 0.0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, v);
  if (ec != std::errc() || ptr != end) not_a_number(field, name, path, line, "a number");
  return v;
}

long long integer_field(std::string_view field, std::string_view name, const std::string& path,
                        std::size_t line, long long empty_value) {
  if (field.empty()) return empty_value;
  long long v = 0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, v);
  if (ec != std::errc() || ptr != end) not_a_number(field, name, path, line, "an integer");
  return v;
}

std::vector<std::string_view> row_fields(std::string_view text, std::size_t header_size,
                                         const std::string& path, std::size_t line) {
  std::vector<std::string_view> f = split_fields(text);
  if (f.size() != header_size) {
    throw std::runtime_error(path + ":" + std::to_string(line) + ": " + std::to_string(f.size()) +
                             " fields, expected " + std::to_string(header_size) +
                             " (as in the header)");
  }
  return f;
}

}  // namespace twr::plot
