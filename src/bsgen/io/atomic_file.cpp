#include "bsgen/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <unistd.h>

#include "bsgen/core/cancellation.hpp"

namespace bsgen::io {

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  throw_if_cancelled(); // an interrupted run starts no further file
  tmp_ = path_;
  tmp_ += ".tmp-" + std::to_string(::getpid());
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (!file_) throw std::runtime_error(path_.string() + ": cannot create file: " + std::strerror(errno));
  static thread_local char buffer[1 << 16];
  std::setvbuf(file_, buffer, _IOFBF, sizeof buffer);
}

AtomicFile::~AtomicFile() {
  if (file_) {
    std::fclose(file_);
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicFile::write(std::string_view data) {
  throw_if_cancelled(); // the destructor then removes the temporary file
  if (!data.empty() && std::fwrite(data.data(), 1, data.size(), file_) != data.size())
    throw std::runtime_error(path_.string() + ": write failed: " + std::strerror(errno));
}

void AtomicFile::commit() {
  if (!file_) throw std::runtime_error(path_.string() + ": commit called twice");
  throw_if_cancelled(); // never rename a file into place after Ctrl-C; the destructor removes it
  bool ok = std::fflush(file_) == 0 && !std::ferror(file_);
  ok = (std::fclose(file_) == 0) && ok;
  file_ = nullptr;
  std::error_code ec;
  if (!ok) {
    std::filesystem::remove(tmp_, ec);
    throw std::runtime_error(path_.string() + ": write failed: " + std::strerror(errno));
  }
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) {
    std::filesystem::remove(tmp_, ec);
    throw std::runtime_error(path_.string() + ": cannot rename temporary file: " + ec.message());
  }
}

void write_text_atomically(const std::filesystem::path& path, std::string_view text) {
  AtomicFile f(path);
  f.write(text);
  f.commit();
}

} // namespace bsgen::io
