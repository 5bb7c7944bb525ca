#pragma once
/// \file
/// Running gnuplot on a script that names its files relative to a working directory (a run directory, a
/// study's output directory). Every plot bagflow draws goes through RunGnuplot, so a relative output
/// directory given on the command line works the same as an absolute one: the directory and the script are
/// made absolute against this process's working directory before gnuplot changes into it.

#include <string>
#include <string_view>

#include "core/process.h"

namespace bagflow::core {

/// A gnuplot double-quoted string literal of `text`: backslashes and double quotes escaped, a line break
/// written as "\n" (gnuplot processes escapes in double-quoted strings).
std::string GnuplotString(std::string_view text);

/// One gnuplot call.
struct GnuplotJob {
  std::string program = "gnuplot";  ///< a path, or a name looked up in PATH
  std::string script_path;          ///< the script; relative paths are taken from this process's directory
  std::string working_dir;          ///< gnuplot changes into it first ("" = this process's directory)
  std::string log_path;             ///< gnuplot's stdout and stderr ("" = discarded)
};

/// Runs gnuplot as `program -e 'cd "<working dir>"' <script>`, both absolute. Returns how it ended (a
/// non-zero exit is a value); throws core::RuntimeError when gnuplot cannot be started, naming the program
/// and the Debian package.
ProcessResult RunGnuplot(const GnuplotJob& job);

}  // namespace bagflow::core
