#pragma once
//! \file atomic_file.hpp
//! Write an output file so that a failed run leaves no partial file: the content goes to a
//! temporary file in the same directory, which is renamed over the target only on success.
#include <functional>
#include <ostream>
#include <string>

namespace semireg {

//! Calls `write(stream)` on a temporary file beside `path`, then renames it to `path`.
//! If `write` throws or the stream fails, the temporary file is removed and an IoError (or the
//! exception from `write`) propagates; `path` is untouched. Binary mode.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write);

}  // namespace semireg
