// The run's output directory: where metrics.csv, the VTK frames and run.json go. run.json is
// written last, so its presence marks a finished run.
#pragma once

#include <string>

namespace dfpbf {

class OutputDir {
 public:
  // Creates dir and its parents; throws std::runtime_error naming dir if that fails or if
  // a file cannot be created in it.
  explicit OutputDir(const std::string& dir);

  const std::string& dir() const { return dir_; }
  // dir/name
  std::string path(const std::string& name) const;
  // dir/vtk/particles_%06ld.vtk; creates dir/vtk on first use.
  std::string vtk_path(long step) const;
  // Writes dir/run.json through a .partial file and a rename, so it is whole or absent.
  void write_summary(const std::string& json_text);
  // Removes run.json, metrics.csv and metrics.csv.partial of an earlier run in this directory,
  // so a rerun that fails cannot leave the old results looking like its own finished run.
  void remove_stale();

 private:
  std::string dir_;
  // Creating vtk/ lazily is a cache, not state callers see, so vtk_path() stays const.
  mutable bool vtk_dir_made_ = false;
};

}  // namespace dfpbf
