#include "bsgen/output/output_folder.hpp"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "bsgen/core/cancellation.hpp"
#include "bsgen/core/error.hpp"

namespace bsgen::output {

namespace fs = std::filesystem;

namespace {

bool listed(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

/// A staging folder of some run ("." + name + ".bsgen-" + pid): never an entry of a user's folder to worry about.
bool is_staging_name(const std::string& entry) {
  return !entry.empty() && entry[0] == '.' && entry.find(".bsgen-") != std::string::npos;
}

} // namespace

OutputFolder::OutputFolder(fs::path dir, bool force, OutputFolderRules rules) : dir_(std::move(dir)) {
  if (dir_.empty()) throw OptionError("the output folder (-o) must not be empty");
  std::error_code ec;
  target_ = fs::is_symlink(dir_, ec) ? fs::canonical(dir_, ec) : dir_;
  if (ec) target_ = dir_;
  target_ = fs::absolute(target_).lexically_normal();
  if (target_.has_filename() == false) target_ = target_.parent_path(); // "out/" → "out"
  const fs::file_status st = fs::status(target_, ec);
  if (!fs::exists(st)) return;
  if (!fs::is_directory(st)) throw OptionError("output folder " + dir_.string() + " exists and is not a folder");
  std::vector<std::string> entries;
  for (const auto& e : fs::directory_iterator(target_, ec)) {
    const std::string name = e.path().filename().string();
    if (!is_staging_name(name)) entries.push_back(name);
  }
  if (ec) throw OptionError("output folder " + dir_.string() + " cannot be read: " + ec.message());
  if (entries.empty()) return;
  std::sort(entries.begin(), entries.end());
  bool marked = false;
  for (const std::string& m : rules.markers)
    marked = marked || listed(entries, m);
  std::string foreign;
  for (const std::string& e : entries)
    if (!listed(rules.names, e) && !listed(rules.markers, e)) {
      foreign = e;
      break;
    }
  if (!marked || !foreign.empty())
    throw OptionError("output folder " + dir_.string() + " is not empty and was not written by bsgen (" +
                      (foreign.empty() ? "no report.json, blocks.json or simulate.json" : "it holds " + foreign) +
                      "); --force replaces only an earlier bsgen output: choose another -o");
  if (!force)
    throw OptionError("output folder " + dir_.string() + " exists and is not empty (use --force to replace it)");
  replaces_ = true;
}

OutputFolder::~OutputFolder() {
  if (!staging_.empty() && !committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

const fs::path& OutputFolder::staging() {
  if (!staging_.empty()) return staging_;
  throw_if_cancelled();
  const fs::path parent = target_.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error(parent.string() + ": cannot create the folder: " + ec.message());
  fs::path s = parent / ("." + target_.filename().string() + ".bsgen-" + std::to_string(::getpid()));
  fs::remove_all(s, ec); // a leftover of an earlier process with the same pid
  if (!fs::create_directory(s, ec) || ec)
    throw std::runtime_error(s.string() + ": cannot create the staging folder: " + (ec ? ec.message() : "exists"));
  staging_ = s;
  return staging_;
}

void OutputFolder::commit() {
  if (committed_) throw std::runtime_error(dir_.string() + ": output folder committed twice");
  staging();
  throw_if_cancelled(); // never swap a folder into place after Ctrl-C; the destructor removes it
  std::error_code ec;
  const fs::file_status st = fs::status(target_, ec);
  if (!fs::exists(st)) {
    fs::rename(staging_, target_, ec);
    if (ec) throw std::runtime_error(dir_.string() + ": cannot move the new output into place: " + ec.message());
    committed_ = true;
    return;
  }
  // Exchange the two folders atomically: at no moment is there no folder at the final path, or a mixed one.
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
    committed_ = true;
    fs::remove_all(staging_, ec); // now the earlier contents
    return;
  }
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
    throw std::runtime_error(dir_.string() + ": cannot replace the output folder: " + std::strerror(errno));
  // No exchange on this file system: move the old folder aside, the new one in, then remove the old.
  const fs::path old = staging_.parent_path() / (staging_.filename().string() + "-old");
  fs::remove_all(old, ec);
  fs::rename(target_, old, ec);
  if (ec) throw std::runtime_error(dir_.string() + ": cannot move the earlier output aside: " + ec.message());
  fs::rename(staging_, target_, ec);
  if (ec) {
    std::error_code back;
    fs::rename(old, target_, back);
    throw std::runtime_error(dir_.string() + ": cannot move the new output into place: " + ec.message());
  }
  committed_ = true;
  fs::remove_all(old, ec);
}

} // namespace bsgen::output
