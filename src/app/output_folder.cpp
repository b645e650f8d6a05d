#include "app/output_folder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "util/collective_error.hpp"
#include "util/error.hpp"
#include "util/shell_quote.hpp"

namespace linkfem {

namespace fs = std::filesystem;

const std::vector<std::string>& run_output_names() {
  // What the analyses write (src/analysis/*_analysis.cpp, src/output/): the
  // quasi-static tables, results and checkpoint with their temporary files,
  // the VTK series, the homogenization reports.
  static const std::vector<std::string> names = {
      "steps.csv",           "solver.log",          "results.h5",      "results.h5.tmp",
      "results.xmf",         "results.xmf.tmp",     "checkpoint.h5",   "checkpoint.h5.tmp",
      "vtk",                 "particles.pvd",       "links.pvd",       "facets.pvd",
      "crack.png",           "crack.png.log",       "homogenization.json", "homogenization.json.tmp",
      "homogenization_kinematic.json", "homogenization_kinematic.json.tmp"};
  return names;
}

namespace {

std::string host_name() {
  char h[256] = "";
  if (gethostname(h, sizeof h - 1) != 0) return "?";
  return h;
}

struct LockHolder {
  long pid = 0;
  std::string host, started;
};

LockHolder read_lock(const fs::path& lock) {
  LockHolder h;
  std::ifstream f(lock);
  std::string key;
  while (f >> key) {
    if (key == "pid") f >> h.pid;
    else if (key == "host") f >> h.host;
    else if (key == "started") f >> h.started;
    else f.ignore(1 << 20, '\n');
  }
  return h;
}

/// A lock left by a run on this host whose process is gone (killed, crashed).
bool stale(const LockHolder& h) {
  if (h.pid <= 0 || h.host != host_name()) return false;
  return kill(pid_t(h.pid), 0) != 0 && errno == ESRCH;
}

std::string now_utc() {
  char t[32] = "";
  const std::time_t s = std::time(nullptr);
  std::strftime(t, sizeof t, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&s));
  return t;
}

/// The lock appears whole or not at all: written to a file of this process,
/// then hard-linked to its name, which fails when the name exists, so exactly
/// one of two runs starting at once gets it and the other always reads a
/// complete holder. Returns 0 or the errno of the failure.
int create_lock(const fs::path& lock) {
  const fs::path mine = lock.string() + "." + std::to_string(getpid());
  const int fd = open(mine.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return errno;
  std::ostringstream s;
  s << "pid " << getpid() << "\nhost " << host_name() << "\nstarted " << now_utc() << "\n";
  const std::string text = s.str();
  const bool ok = write(fd, text.data(), text.size()) == ssize_t(text.size());
  int err = ok ? 0 : errno;
  close(fd);
  if (ok && link(mine.c_str(), lock.c_str()) != 0) err = errno;
  unlink(mine.c_str());
  return err;
}

void take_lock(const std::string& dir) {
  const fs::path lock = fs::path(dir) / OutputFolder::kLockName;
  int err = create_lock(lock);
  if (err == EEXIST) {
    const LockHolder h = read_lock(lock);
    if (stale(h)) {
      std::fprintf(stderr, "linkfem: note: %s was left by linkfem run %ld, which is no longer running; taking it over\n",
                   lock.c_str(), h.pid);
      unlink(lock.c_str());
      err = create_lock(lock);
    }
    if (err == EEXIST)
      throw InputError("output folder '" + dir + "' is in use by another linkfem run (pid " + std::to_string(h.pid) +
                       " on " + (h.host.empty() ? "?" : h.host) + ", started " +
                       (h.started.empty() ? "?" : h.started) +
                       "): wait for it to end or choose another folder with -o (if no such run is going on, "
                       "remove " + lock.string() + ")");
  }
  if (err != 0) throw InputError("cannot write in output folder '" + dir + "': " + std::strerror(err));
}

/// The earlier run's files in `dir` ("vtk/" for a folder).
std::vector<std::string> earlier_run_files(const std::string& dir) {
  std::vector<std::string> found;
  for (const auto& name : run_output_names()) {
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(fs::path(dir) / name, ec);
    if (fs::exists(st)) found.push_back(name + (fs::is_directory(st) ? "/" : ""));
  }
  return found;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

void settle_earlier_run(const std::string& dir, OutputFolder::Previous previous) {
  const std::vector<std::string> found = earlier_run_files(dir);
  if (found.empty() || previous == OutputFolder::Previous::Continue) return;
  if (previous == OutputFolder::Previous::Refuse) {
    std::error_code ec;
    const bool checkpoint = fs::exists(fs::path(dir) / "checkpoint.h5", ec);
    throw InputError("output folder '" + dir + "' holds the results of an earlier run (" + joined(found) +
                     "); linkfem does not overwrite them: choose another folder with -o" +
                     (checkpoint ? ", continue that run with --restart " +
                                       shell_quoted((fs::path(dir) / "checkpoint.h5").string())
                                 : std::string()) +
                     ", or give --overwrite to replace them");
  }
  // Remove every file of the run the folder holds before anything is written,
  // so that the folder never holds files of two runs.
  for (const auto& name : run_output_names()) {
    std::error_code ec;
    fs::remove_all(fs::path(dir) / name, ec);
    if (ec)
      throw InputError("--overwrite: cannot remove '" + (fs::path(dir) / name).string() + "': " + ec.message());
  }
  std::fprintf(stderr, "linkfem: note: --overwrite: removed the earlier run's %s from '%s'\n", joined(found).c_str(),
               dir.c_str());
}

}  // namespace

OutputFolder::OutputFolder(const std::string& dir, Previous previous, MPI_Comm comm) : dir_(dir) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  root_ = rank == 0;
  agree_on_input_errors(comm, [&] {
    if (!root_) return;
    if (dir.empty()) throw InputError("empty output folder name");
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
      throw InputError("output folder '" + dir + "' is a file, expected a folder");
    created_ = fs::create_directories(dir, ec);
    if (ec) throw InputError("cannot create output folder '" + dir + "': " + ec.message());
    try {
      take_lock(dir);
      locked_ = true;
      settle_earlier_run(dir, previous);
    } catch (...) {
      release();
      throw;
    }
  });
}

OutputFolder::~OutputFolder() { release(); }

void OutputFolder::release() noexcept {
  if (!root_) return;
  std::error_code ec;
  if (locked_) fs::remove(fs::path(dir_) / kLockName, ec);
  // A run refused before it wrote anything leaves no folder behind.
  if (created_ && fs::is_empty(dir_, ec) && !ec) fs::remove(dir_, ec);
  locked_ = created_ = false;
}

}  // namespace linkfem
