#pragma once
// Reading the project's CSV files: comma lines, no quoting (none of our writers quote).

#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace twr::plot {

/// The fields of one comma-separated line, views into `line`. A trailing '\r' is dropped;
/// "a,,b" has an empty middle field and "" has one empty field.
std::vector<std::string_view> split_fields(std::string_view line);

/// "a,b,c" from the fields.
std::string join_fields(const std::vector<std::string_view>& fields);

/// Opens `path` for reading. Throws std::runtime_error "cannot open PATH: REASON".
std::ifstream open_input(const std::string& path);

/// The fields of data line `line` (1-based) of `path`, which must have as many as the
/// header. Throws std::runtime_error "PATH:LINE: N fields, expected M (as in the header)".
std::vector<std::string_view> row_fields(std::string_view text, std::size_t header_size,
                                         const std::string& path, std::size_t line);

/// A field as a double; NaN when empty. Throws std::runtime_error "PATH:LINE: column
/// 'NAME' is not a number (got 'FIELD')".
double number_field(std::string_view field, std::string_view name, const std::string& path,
                    std::size_t line);

/// A field as an integer; `empty_value` when empty. Throws like number_field.
long long integer_field(std::string_view field, std::string_view name, const std::string& path,
                        std::size_t line, long long empty_value);

}  // namespace twr::plot
