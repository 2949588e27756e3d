#pragma once
// What one upload holds: a model and its companions (a glTF's .bin and textures, an OBJ's
// .mtl and images), sent as several files or as one .zip. GL-free and I/O-free: the model
// store writes the result.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace atelier::server {

struct UploadFile {
  std::string path;  // relative, '/'-separated, checked by uploadPath
  std::string bytes;
};

struct UploadLimits {
  std::size_t maxFiles = 256;
  std::size_t maxBytes = std::size_t{64} << 20;  // all files together, unpacked
};

// A client's file name or archive entry as a safe relative path: each component non-empty,
// at most 255 bytes, valid UTF-8 without control characters, '\\' or ':'; "a/./b" folds.
// Returns empty for entries to skip silently (hidden files and folders such as ".DS_Store"
// and "__MACOSX/"). Throws Error(kInvalidArgument, field "file") for a path that is absolute,
// climbs out with "..", or is unusable, naming it.
std::string uploadPath(std::string_view name);

// The entries of a .zip held in memory (regular files only; folders, links and skipped names
// dropped). Throws Error(kInvalidArgument, "file") when it is not a readable zip or an entry
// is encrypted or corrupt, Error(kLimitExceeded) past `limits` (counted while inflating, so
// a zip bomb stops at the limit).
std::vector<UploadFile> unpackZip(std::string_view zip, const UploadLimits& limits);

// The index of the file to render: the one model file (a format Assimp reads, by extension)
// among `files`, or the one whose path or file name is `main`. Throws Error(kInvalidArgument,
// "file") when there is no model file, or several and `main` does not pick one (naming them).
std::size_t mainModelIndex(const std::vector<UploadFile>& files, const std::string& main);

}  // namespace atelier::server
