#include "output/crack_picture.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace linkfem {

namespace {

/// $LINKFEM_SCRIPT_DIR, the source tree this linkfem was built from, the installed scripts.
std::string find_script(const char* name) {
  namespace fs = std::filesystem;
  if (const char* dir = std::getenv("LINKFEM_SCRIPT_DIR"); dir && fs::exists(fs::path(dir) / name))
    return (fs::path(dir) / name).string();
  for (const char* dir : {LINKFEM_SOURCE_SCRIPT_DIR, LINKFEM_INSTALLED_SCRIPT_DIR})
    if (fs::exists(fs::path(dir) / name)) return (fs::path(dir) / name).string();
  return "";
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

bool draw_crack_picture(const std::string& results_h5, const std::string& png) {
  const std::string script = find_script("plot_crack.py");
  if (script.empty()) {
    std::fprintf(stderr, "linkfem: warning: no crack picture: scripts/plot_crack.py not found (set LINKFEM_SCRIPT_DIR)\n");
    return false;
  }
  const std::string log = png + ".log";
  const std::string cmd = "/usr/bin/python3 " + quoted(script) + " " + quoted(results_h5) + " --out " + quoted(png) +
                          " > " + quoted(log) + " 2>&1";
  std::fflush(stdout);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::fprintf(stderr,
                 "linkfem: warning: no crack picture: %s failed (python3 with matplotlib and h5py is needed: "
                 "apt-get install python3-matplotlib python3-h5py); its output is in %s\n",
                 script.c_str(), log.c_str());
    return false;
  }
  std::filesystem::remove(log);
  return true;
}

}  // namespace linkfem
