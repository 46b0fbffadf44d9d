// A batch's output folder: one run at a time (an flock on OUT/.batch.lock), and what killed runs left behind
// removed before the next one starts. GL-free (target gesture_batch_data). Behaviour: docs/batch.md, "Failures
// and recovery".
//
//   gesture::batch::OutputFolderLock lock("out");          // Error "batch.locked" when another batch runs there
//   gesture::batch::RemoveLeftovers("out", {"wave", "calm"});
#pragma once

#include <string>
#include <vector>

namespace gesture::batch {

// The lock file inside the output folder (left in place: removing it would race with a run about to lock it).
inline constexpr const char* kLockFile = ".batch.lock";

// Holds an exclusive flock on OUT/.batch.lock for its lifetime. The lock belongs to the open file, so forked
// render processes share it and it ends with the last of them: a batch is "running" while any of its processes
// lives, and a kill -9 releases it. Throws Error "batch.locked" when another process holds it, "io.write" when
// the file cannot be created.
class OutputFolderLock {
 public:
  explicit OutputFolderLock(const std::string& output_dir);
  ~OutputFolderLock();
  OutputFolderLock(const OutputFolderLock&) = delete;
  OutputFolderLock& operator=(const OutputFolderLock&) = delete;

 private:
  int fd_ = -1;
};

// What runs that were killed leave (call with the lock held, so no live run owns any of it): the staging folders
// OUT/<id>/.staging-<pid>/ of every item id, whatever their pid (a dead render's pid may belong to another
// process by now), and the temporaries <name>.tmp-<pid> of atomic writes in OUT and OUT/<id>/. Returns how many
// entries were removed.
int RemoveLeftovers(const std::string& output_dir, const std::vector<std::string>& item_ids);

}  // namespace gesture::batch
