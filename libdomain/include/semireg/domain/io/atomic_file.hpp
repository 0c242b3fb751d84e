#pragma once
//! \file atomic_file.hpp
//! Write an output file so that a failed run leaves no partial file: the content goes to a
//! temporary file in the same directory, created exclusively (O_CREAT|O_EXCL|O_NOFOLLOW, random
//! name `.<stem>.semireg-tmp-XXXXXX<ext>`), which is renamed over the target only on success.
//! While an OutputBatch is open, the renames wait for its commit(): a command writes all its
//! outputs or none. install_temporary_cleanup() makes SIGINT/SIGTERM/SIGHUP remove the
//! temporaries; SIGKILL cannot be caught and may leave one (docs/cli.md).
#include <functional>
#include <ostream>
#include <string>

namespace semireg {

//! Calls `write(stream)` on a temporary file beside `path`, then renames it to `path` (or, inside
//! an OutputBatch, at its commit()). If `write` throws or the stream fails, the temporary file is
//! removed and an IoError (or the exception from `write`) propagates; `path` is untouched. An
//! existing `path` that is not a regular file (device, FIFO, symlink, directory) is refused with
//! IoError, never replaced. Binary mode.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write);

//! The same for writers that need a file name (OpenImageIO): `write(name)` must write the file
//! `name`, a /proc/self/fd path of the exclusively created temporary, and throw on failure.
void write_file_atomically_named(const std::string& path,
                                 const std::function<void(const std::string& name)>& write);

//! All or none: while one is alive (at most one per process), write_file_atomically keeps every
//! output in its temporary; commit() renames them all into place; the destructor removes the
//! temporaries not committed (an exception, an error return).
class OutputBatch {
 public:
  OutputBatch();
  ~OutputBatch();
  OutputBatch(const OutputBatch&) = delete;
  OutputBatch& operator=(const OutputBatch&) = delete;
  //! Renames the temporaries in the order written. \throws IoError (the rest are removed).
  void commit();
};

//! Outputs never replace this file (by device and inode, so any name of it): a command's input.
//! A write whose target is it throws IoError and leaves it untouched. The tool checks the outputs
//! it names before running; this also covers the ones the library names (--dump-dir panels).
void protect_input(const std::string& path);

//! SIGINT, SIGTERM and SIGHUP unlink the temporaries still open, then end the process as the
//! signal would (async-signal-safe: a fixed table of C strings, unlink, re-raise).
void install_temporary_cleanup();

//! Infix of every temporary's name (for docs and tests): `.<stem>.semireg-tmp-XXXXXX<ext>`.
inline constexpr const char* kTemporaryInfix = ".semireg-tmp-";

}  // namespace semireg
