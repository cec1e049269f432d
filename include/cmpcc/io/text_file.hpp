#pragma once
/// @file
/// Reading a whole input file as text, with the checks every loader shares.

#include <string>

namespace cmpcc::io {

/// The bytes of the regular file `path`. Throws LoadError naming the file when it does not
/// exist, is a directory or another non-regular file (a FIFO or a device would block or never
/// end), cannot be opened or read (the system's reason in the message), or holds a NUL byte
/// (binary data: every cmpcc input is text; the offset of the first NUL is the location).
/// An empty file is returned as it is: each format words its own "empty" error.
std::string readTextFile(const std::string& path);

}  // namespace cmpcc::io
