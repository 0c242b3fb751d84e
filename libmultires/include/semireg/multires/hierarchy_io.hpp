#pragma once
//! \file hierarchy_io.hpp
//! The .smr hierarchy file (format version 2, specified in docs/format.md; version 1 files, which
//! have no crease/corner section, are still read): little-endian binary; magic, version, scheme
//! and boundary options, frame convention, base mesh with its crease and corner tags, per-level
//! counts, details per level (binary doubles), optionally every level's control points and the
//! finest colours, provenance JSON, and an FNV-1a 64 checksum over all bytes before it.
#include <cstdint>
#include <string>

#include "semireg/multires/hierarchy.hpp"

namespace semireg::multires {

struct SmrWriteOptions {
  //! Also store every level's control points (readers without a Loop implementation need them).
  bool include_control_points = true;
  void validate() const {}
};

//! Writes atomically (write_file_atomically). \throws IoError, InvalidInput (inconsistent
//! hierarchy).
void write_hierarchy(const Hierarchy& hierarchy, const std::string& path,
                     const SmrWriteOptions& options = {});

//! Reads and verifies (regular file, magic and version before the rest is read, checksum, every
//! count against F_j = F_0 4^j, the base's Loop refinement and the file size before it sizes an
//! allocation, options, finiteness), then synthesises the control points if not stored.
//! \throws InvalidInput "<path>: <what is wrong>" for a missing, special (directory, FIFO,
//! device), truncated or corrupted file.
Hierarchy read_hierarchy(const std::string& path);

//! The same checks on the bytes of a whole .smr file already in memory (`name` is used in the
//! messages); what read_hierarchy does after reading the file, and the fuzzer's entry point.
Hierarchy parse_hierarchy(const std::string& name, const unsigned char* data, size_t size);

//! FNV-1a 64 of a byte range, and of a whole file as "fnv1a64:<16 lower-case hex digits>"
//! (provenance hash of the input). \throws InvalidInput if the file cannot be read.
uint64_t fnv1a64(const void* data, size_t size, uint64_t seed = 0xcbf29ce484222325ULL);
std::string hash_file(const std::string& path);

}  // namespace semireg::multires
