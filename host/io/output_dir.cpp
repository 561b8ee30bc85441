#include "io/output_dir.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace fs = std::filesystem;

namespace dfpbf {
namespace {

void make_directory(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("output directory " + dir + ": cannot create: " + ec.message());
  // create_directories reports no error when dir already exists, even as a regular file.
  if (!fs::is_directory(dir, ec)) throw std::runtime_error("output directory " + dir + ": not a directory");
}

}  // namespace

OutputDir::OutputDir(const std::string& dir) : dir_(dir) {
  make_directory(dir_);
  // Permission bits and access() mislead (root, ACLs, read-only mounts); creating a file is
  // the only test that answers the real question, and it fails now rather than at the end.
  const std::string probe = path(".dfpbf_write_probe");
  std::FILE* f = std::fopen(probe.c_str(), "w");
  if (!f) {
    throw std::runtime_error("output directory " + dir_ + ": not writable: " + std::strerror(errno));
  }
  std::fclose(f);
  std::remove(probe.c_str());
}

std::string OutputDir::path(const std::string& name) const { return (fs::path(dir_) / name).string(); }

std::string OutputDir::vtk_path(long step) const {
  const std::string vtk_dir = path("vtk");
  if (!vtk_dir_made_) {
    make_directory(vtk_dir);
    vtk_dir_made_ = true;
  }
  char name[64];
  std::snprintf(name, sizeof name, "particles_%06ld.vtk", step);
  return (fs::path(vtk_dir) / name).string();
}

void OutputDir::write_summary(const std::string& json_text) {
  const std::string final_path = path("run.json");
  const std::string partial = final_path + ".partial";
  std::FILE* f = std::fopen(partial.c_str(), "w");
  if (!f) throw std::runtime_error("summary: cannot open " + partial + ": " + std::strerror(errno));
  const bool written =
      std::fwrite(json_text.data(), 1, json_text.size(), f) == json_text.size() && std::fflush(f) == 0;
  const int write_err = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    const int err = written ? errno : write_err;
    std::remove(partial.c_str());
    throw std::runtime_error("summary: cannot write " + partial + ": " + std::strerror(err));
  }
  if (std::rename(partial.c_str(), final_path.c_str()) != 0) {
    const int err = errno;
    std::remove(partial.c_str());
    throw std::runtime_error("summary: cannot rename " + partial + " to " + final_path + ": " + std::strerror(err));
  }
}

void OutputDir::remove_stale() {
  // run.json first: if a later removal fails, the directory no longer claims a finished run.
  for (const char* name : {"run.json", "metrics.csv", "metrics.csv.partial"}) {
    const std::string p = path(name);
    std::error_code ec;
    fs::remove(p, ec);  // a missing file is not an error for fs::remove
    if (ec) throw std::runtime_error("output directory " + dir_ + ": cannot remove stale " + p + ": " + ec.message());
  }
}

}  // namespace dfpbf
