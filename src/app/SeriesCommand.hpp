#pragma once
#include <string>
#include <vector>

namespace hf {

// `heapflow series DIR NAME...`: a table of recorded series from
// DIR/series.json, one row every `every` samples (the last always shown).
std::string series_table(const std::string& dir, const std::vector<std::string>& names, int every);

// `heapflow recover DIR`: undoes the flush a killed run left unfinished in
// DIR/run.h5 (io/UndoLog.hpp), makes run.xdmf and fields.xdmf again from it
// (io/XdmfIndex.hpp) and says what it did. RunError if a live run is
// writing the file.
std::string recover_run_file(const std::string& dir);

} // namespace hf
