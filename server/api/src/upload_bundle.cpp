#include "upload_bundle.hpp"

#include <archive.h>
#include <archive_entry.h>

#include <memory>

#include "atelier/core/error.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/http/utf8.hpp"
#include "atelier/import/scene_import.hpp"

namespace atelier::server {

namespace {

[[noreturn]] void badUpload(const std::string& why) {
  throw Error(ErrorCode::kInvalidArgument, why, "file");
}

std::string named(std::string_view name) {
  return "'" + http::printable(name, 120) + "'";
}

}  // namespace

std::string uploadPath(std::string_view name) {
  if (name.empty()) badUpload("an uploaded file has no name");
  if (name.size() > 1024) badUpload("an uploaded file's name is longer than 1024 bytes");
  if (!http::isValidUtf8(name)) badUpload("an uploaded file's name is not UTF-8");
  if (name.front() == '/' || name.front() == '\\')
    badUpload("the uploaded path " + named(name) + " is absolute");
  std::string out;
  int depth = 0;
  std::size_t start = 0;
  while (start <= name.size()) {
    const std::size_t end = std::min(name.find('/', start), name.size());
    const std::string_view part = name.substr(start, end - start);
    start = end + 1;
    if (part.empty() || part == ".") continue;
    if (part == "..") badUpload("the uploaded path " + named(name) + " climbs out with '..'");
    if (part[0] == '.' || part == "__MACOSX") return {};  // metadata of the packer's machine
    if (part.size() > 255) badUpload("a part of the uploaded path " + named(name) + " is too long");
    for (unsigned char c : part)
      if (c < 0x20 || c == 0x7f || c == '\\' || c == ':')
        badUpload("the uploaded path " + named(name) + " has a character files cannot have");
    if (++depth > 16) badUpload("the uploaded path " + named(name) + " is nested too deeply");
    out += (out.empty() ? "" : "/") + std::string(part);
  }
  if (out.empty()) badUpload("the uploaded path " + named(name) + " names no file");
  return out;
}

std::vector<UploadFile> unpackZip(std::string_view zip, const UploadLimits& limits) {
  const std::unique_ptr<archive, decltype(&archive_read_free)> a(archive_read_new(),
                                                                 archive_read_free);
  if (!a) throw Error(ErrorCode::kInternal, "cannot read archives (out of memory)");
  archive_read_support_format_zip(a.get());  // zip alone: the parser exposed to clients
  if (archive_read_open_memory(a.get(), zip.data(), zip.size()) != ARCHIVE_OK)
    badUpload("the .zip cannot be read: it is not a zip archive, or it is damaged");
  std::vector<UploadFile> files;
  std::size_t total = 0;
  archive_entry* entry = nullptr;
  for (;;) {
    const int rc = archive_read_next_header(a.get(), &entry);
    if (rc == ARCHIVE_EOF) break;
    if (rc != ARCHIVE_OK && rc != ARCHIVE_WARN)
      badUpload("the .zip is damaged (its list of files cannot be read)");
    const char* rawName = archive_entry_pathname_utf8(entry);
    if (!rawName) rawName = archive_entry_pathname(entry);
    const std::string name = rawName ? rawName : "";
    if (archive_entry_filetype(entry) != AE_IFREG) continue;  // folders, links
    if (archive_entry_is_encrypted(entry))
      badUpload("the .zip's entry " + named(name) + " is encrypted");
    const std::string path = uploadPath(name);
    if (path.empty()) continue;
    if (files.size() >= limits.maxFiles)
      throw Error(ErrorCode::kLimitExceeded,
                  "the .zip holds more than " + std::to_string(limits.maxFiles) + " files", "file");
    UploadFile file{path, {}};
    char block[64 * 1024];
    for (;;) {
      const la_ssize_t n = archive_read_data(a.get(), block, sizeof block);
      if (n == 0) break;
      if (n < 0) badUpload("the .zip's entry " + named(name) + " is damaged");
      total += static_cast<std::size_t>(n);
      if (total > limits.maxBytes)
        throw Error(ErrorCode::kLimitExceeded,
                    "the .zip unpacks to more than " + std::to_string(limits.maxBytes >> 20) +
                        " MiB (the upload limit)",
                    "file");
      file.bytes.append(block, static_cast<std::size_t>(n));
    }
    files.push_back(std::move(file));
  }
  return files;
}

std::size_t mainModelIndex(const std::vector<UploadFile>& files, const std::string& main) {
  std::vector<std::size_t> models;
  for (std::size_t i = 0; i < files.size(); ++i)
    if (isModelFile(files[i].path)) models.push_back(i);
  const auto fileName = [](const std::string& path) {
    const std::size_t slash = path.rfind('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
  };
  if (!main.empty()) {
    for (std::size_t i : models)
      if (files[i].path == main || fileName(files[i].path) == main) return i;
    badUpload("main=" + named(main) + " is not one of the upload's model files");
  }
  if (models.size() == 1) return models[0];
  if (models.empty()) {
    std::string names;
    for (std::size_t i = 0; i < files.size() && i < 8; ++i)
      names += (i ? ", " : "") + named(files[i].path);
    badUpload("the upload holds no model file (a format Assimp reads, by its extension): " +
              (names.empty() ? std::string("it is empty") : names));
  }
  std::string names;
  for (std::size_t k = 0; k < models.size() && k < 8; ++k)
    names += (k ? ", " : "") + named(files[models[k]].path);
  badUpload("the upload holds several models (" + names +
            "): name the one to render with main=NAME");
}

}  // namespace atelier::server
