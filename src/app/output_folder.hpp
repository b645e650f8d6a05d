#pragma once
/// The output folder of a run, claimed before any heavy work (docs/robustness.md,
/// "Output folders"):
///  - created if missing, and found writable, before the model is built;
///  - locked: OUTDIR/.linkfem.lock holds the pid and host of the run that
///    writes there, a second run into the same folder is refused naming it
///    (a lock whose process is gone is taken over, with a note);
///  - never mixed: a folder holding the results of an earlier run is refused
///    unless the run continues that run (--restart from the folder's own
///    checkpoint, a resumable sweep) or --overwrite is given, which removes
///    the earlier run's files first and says which.
/// Released (the lock removed, a folder this run created and left empty
/// removed too) when the object goes out of scope, also on errors.
#include <mpi.h>

#include <string>
#include <vector>

namespace linkfem {

/// The names a linkfem run writes in its output folder (files and folders):
/// a writer that adds a file adds its name here (ctest cli_output_folder
/// fails when a quasi-static run leaves one that --overwrite does not remove).
const std::vector<std::string>& run_output_names();

class OutputFolder {
 public:
  enum class Previous {
    Refuse,     ///< an earlier run's files: error (the default)
    Overwrite,  ///< --overwrite: remove them first, and say so
    Continue,   ///< this run continues the one in the folder (restart, resumable sweep)
  };

  /// Collective; rank 0 touches the file system, every rank throws the same
  /// InputError when the folder cannot be used.
  OutputFolder(const std::string& dir, Previous previous, MPI_Comm comm);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::string& dir() const { return dir_; }
  static constexpr const char* kLockName = ".linkfem.lock";

 private:
  void release() noexcept;

  std::string dir_;
  bool root_ = false;
  bool created_ = false;  ///< this run made the folder
  bool locked_ = false;
};

}  // namespace linkfem
