#pragma once
// Output files appear whole or not at all: data is written to "<name>.tmp-<pid>" and renamed on commit().
// If the writer throws (or the object dies without commit), the temporary file is removed. After a cancellation
// request (core/cancellation.hpp: Ctrl-C) the constructor, write() and commit() throw Cancelled, so an interrupted
// run leaves only the files it had already completed, never a temporary or half-written one.

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace bsgen::io {

/// Writes `text` to `path` through an AtomicFile (whole or not at all).
void write_text_atomically(const std::filesystem::path& path, std::string_view text);

class AtomicFile {
public:
  /// Opens the temporary file; throws std::runtime_error naming `path` if it cannot be created.
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* handle() { return file_; }
  void write(std::string_view data);
  /// Flushes, closes and renames onto the final path; throws on I/O failure (disk full, …).
  void commit();

private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::FILE* file_ = nullptr;
};

} // namespace bsgen::io
