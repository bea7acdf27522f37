#pragma once
// An output folder that is replaced as a whole: a command writes into a fresh staging folder beside the final one,
// and commit() swaps it into place (renameat2 RENAME_EXCHANGE where the file system has it, else two renames), then
// removes the earlier contents. A run that fails or is interrupted (Ctrl-C) before commit leaves the earlier folder
// as it was and removes the staging folder; files of an earlier run never mix with new ones.

#include <filesystem>
#include <string>
#include <vector>

namespace bsgen::output {

/// What counts as a folder bsgen wrote: it holds one of `markers` (e.g. report.json) and nothing but `names` (files
/// or folders bsgen writes, e.g. grid.vtu, exastencils). Hidden staging folders of other runs are not considered.
struct OutputFolderRules {
  std::vector<std::string> markers;
  std::vector<std::string> names;
};

class OutputFolder {
public:
  /// Checks `dir` before any work: absent, or an empty folder, is fine; an earlier bsgen output folder (`rules`) is
  /// replaced only with `force` (else OptionError "… exists and is not empty (use --force to replace it)"); a
  /// non-empty folder bsgen did not write is refused even with `force` (OptionError naming an entry bsgen does not
  /// write, or the missing marker), and so is a path that exists and is not a folder. Nothing is created yet.
  OutputFolder(std::filesystem::path dir, bool force, OutputFolderRules rules);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// The folder to write into: "<parent>/.<name>.bsgen-<pid>", created (with the parent) on the first call.
  /// Throws std::runtime_error when it cannot be created.
  const std::filesystem::path& staging();
  /// Moves the staging folder into place as `dir` and removes what `dir` held. Throws Cancelled after Ctrl-C (the
  /// destructor then removes the staging folder) and std::runtime_error when the swap fails (the earlier folder is
  /// then left in place).
  void commit();
  /// The final folder as given.
  const std::filesystem::path& path() const { return dir_; }
  /// True when `dir` held an earlier bsgen output that commit() replaces.
  bool replaces() const { return replaces_; }

private:
  std::filesystem::path dir_;     ///< as given
  std::filesystem::path target_;  ///< where the swap happens (a symbolic link to a folder is followed)
  std::filesystem::path staging_; ///< empty until staging()
  bool replaces_ = false;
  bool committed_ = false;
};

} // namespace bsgen::output
