#pragma once
#include <string>
#include <vector>

namespace hf {

// `heapflow series DIR NAME...`: a table of recorded series from
// DIR/series.json, one row every `every` samples (the last always shown).
std::string series_table(const std::string& dir, const std::vector<std::string>& names, int every);

} // namespace hf
