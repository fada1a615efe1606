// Files that appear whole or not at all: write to PATH.tmp, fsync, rename over PATH, fsync the
// folder. A crash or a full disk leaves the old file (or none), never half a new one.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

#include "result.hpp"

namespace phenorig {

// Makes the finished temporary file `tmp` the file at `path`.
Result<void> CommitTempFile(const std::string& tmp, const std::string& path);

// Writes `bytes` to `path` atomically; on failure (ENOSPC included) the temporary file is removed
// and the error names the path and the reason.
Result<void> WriteFileAtomically(const std::string& path, std::string_view bytes);

// Bytes free to an unprivileged writer on the filesystem holding `folder`.
Result<unsigned long long> FreeBytes(const std::string& folder);

}  // namespace phenorig
