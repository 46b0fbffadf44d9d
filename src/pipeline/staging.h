// A staging folder for one run's outputs: OUT/.staging-<pid>/ receives every file; Commit() moves them into OUT
// (one rename each, same filesystem) and removes OUT's outputs of earlier runs that this run did not write. If
// the run fails before Commit, the destructor removes the staging folder and OUT keeps what it held.
// Staging folders of killed runs (their pid no longer alive) are removed when the next run starts in OUT.
//
//   StagingDir staging("renders/wave");
//   WriteFileAtomic(staging.path() + "/timing.json", text);
//   staging.Commit({"timing.json"}, kKnownOutputs);
#pragma once

#include <string>
#include <vector>

namespace gesture::pipeline {

class StagingDir {
 public:
  // Creates output_dir (and parents) and the staging folder inside it. Throws Error "io.write".
  explicit StagingDir(std::string output_dir);
  ~StagingDir();
  StagingDir(const StagingDir&) = delete;
  StagingDir& operator=(const StagingDir&) = delete;

  const std::string& path() const { return path_; }
  // Moves `written` (names relative to the staging folder) into the output folder, removes every name of
  // `known_outputs` that is not in `written`, then removes the staging folder. Throws Error "io.write".
  void Commit(const std::vector<std::string>& written, const std::vector<std::string>& known_outputs);

 private:
  std::string output_dir_;
  std::string path_;
  bool committed_ = false;
};

// Removes OUT/.staging-<pid> folders whose process is gone. Returns how many were removed.
int RemoveStaleStaging(const std::string& output_dir);

}  // namespace gesture::pipeline
