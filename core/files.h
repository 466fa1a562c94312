#pragma once
// Small file-system helpers shared by every module (one implementation each).
// Errors are Status values whose messages name the path.
#include <string>

#include "core/status.h"

namespace evtrack {

// Creates `dir` and its parents (like mkdir -p); the folder must end up
// existing and writable.
Status MakeDirs(const std::string& dir);

// Whole file into *text.
Status ReadTextFile(const std::string& path, std::string* text);

// Writes `text` to `path` + ".tmp.<pid>" then renames it into place, so a
// reader never sees a half-written file (POSIX rename is atomic within a
// file system).
Status WriteFileAtomic(const std::string& path, const std::string& text);

// Renames `from` to `to` (replacing `to`); the error names both.
Status RenameFile(const std::string& from, const std::string& to);

// True if `path` does not exist or is an empty folder.
bool IsMissingOrEmptyDir(const std::string& path);

bool IsDirectory(const std::string& path);

}  // namespace evtrack
