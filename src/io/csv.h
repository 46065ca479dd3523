#pragma once
// CSV cells and records, the one way wirewave writes and reads them.
#include <string>
#include <vector>

namespace wirewave {

/// One cell as written: quoted (quotes doubled) only when it holds a comma, quote or line break,
/// so equal data always gives equal bytes.
std::string csv_cell(const std::string& text);

/// One record split into its cells, quotes as csv_cell writes them.
std::vector<std::string> csv_split(const std::string& line);

}  // namespace wirewave
