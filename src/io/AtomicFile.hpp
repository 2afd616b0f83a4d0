#pragma once
// Replacing a file so that a reader, a crash or a full disk never sees half of
// it: write a temporary file beside it, check every write, fsync, then rename.
#include <string>
#include <string_view>

namespace hf {

// Writes bytes to path atomically. On any failure the temporary file is
// removed, the old file (if any) stays, and RunError says
// "PATH: cannot write WHAT (K of N bytes): REASON". durable = false skips the
// fsync: the file then survives a killed process but not a lost machine, for
// files rewritten often that can be made again (run.xdmf from run.h5).
void write_file_atomically(const std::string& path, std::string_view bytes, const std::string& what,
                           bool durable = true);

} // namespace hf
