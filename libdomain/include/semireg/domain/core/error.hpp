#pragma once
//! \file error.hpp
//! The one exception hierarchy of semireg. The `semireg` tool maps each type to a stable
//! exit code (docs/cli.md): InvalidOptions -> 2, InvalidInput -> 3, ProcessingError -> 4,
//! anything else -> 1 (internal error).
#include <stdexcept>
#include <string>

namespace semireg {

//! Root of every error semireg throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! The input (a file, a mesh, a hierarchy) is unusable. Messages name the file, the problem and
//! the first offending element, e.g. "pig.stl: 421 non-manifold vertices (first: vertex 17 ...)".
class InvalidInput : public Error {
 public:
  using Error::Error;
};

//! An option value breaks its documented rule. Messages name the field, the value and the rule.
class InvalidOptions : public Error {
 public:
  using Error::Error;
};

//! The input was valid but a stage could not produce a correct result (a solver failed, a
//! decomposition lost a region, an output file could not be written).
class ProcessingError : public Error {
 public:
  using Error::Error;
};

//! A numerical solver did not give a usable solution.
class SolverFailure : public ProcessingError {
 public:
  using ProcessingError::ProcessingError;
};

//! Writing an output file failed (the partial file has been removed).
class IoError : public ProcessingError {
 public:
  using ProcessingError::ProcessingError;
};

}  // namespace semireg
