#pragma once
// An HDF5 file driver that makes each flush of run.h5 all or nothing.
//
// HDF5 updates a file's metadata in place and in several writes, so a
// process killed during H5Fflush leaves a file whose groups point at blocks
// half rewritten: in a fault-injection run (a kill at the k-th write, for
// 96 values of k) 39 files lost every frame ("bad heap free list").
// HDF5 1.10 offers no journal to a 1.8-format file (SWMR needs the 1.10
// superblock, which refuses to open after a crash until h5clear is run).
//
// So this driver (POSIX I/O, like HDF5's sec2) keeps an undo log, PATH.undo:
// before it overwrites bytes the last commit left in the file, it appends
// their old contents to the log. commit() after a flush empties the log. A
// kill at any moment leaves the file as of its last commit plus logged
// changes, and roll_back() undoes them. The file itself is a plain HDF5
// file: any reader opens it with the default driver.
//
// The writer holds an exclusive flock on the log, so roll_back() never
// touches a file that a live process is writing, and a second writer is
// refused. The log is not fsynced: it guards against a killed process, not
// a lost machine.
#include <hdf5.h>

#include <string>

namespace hf::h5 {

// Sets a file access list to the undo-log driver.
void use_undo_log(hid_t fapl);
// After H5Fflush(file) succeeded: the file on disk is whole, forget the log.
void commit(hid_t file);
// If PATH.undo holds changes and no process holds it, undoes them, so PATH
// is as its last commit left it, and removes the log (a clean one too).
enum class RollBack { nothing, undone, busy }; // busy: a live writer holds the log
RollBack roll_back(const std::string& path);
// The log's path for a file.
std::string undo_log_path(const std::string& path);

} // namespace hf::h5
