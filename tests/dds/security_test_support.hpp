// Shared by the DDS Security test files (security_dds_test, security_separation_dds_test): one set
// of throw-away credentials for the whole binary, role directories, forked parties, and the
// "Not Allowed By Security" check.
#pragma once

#include <catch2/catch.hpp>

#include <sys/prctl.h>
#include <sys/wait.h>

#include <csignal>
#include <unistd.h>

#include <cstdio>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "hexnav/bridge/tap.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/qos.hpp"
#include "hexnav/dds/security.hpp"
#include "fleet_checks.hpp"
#include "process.hpp"
#include "services.hpp"

using namespace hexnav::test;
namespace dds = hexnav::dds;

namespace hexnav::security_test {

// make-credentials.sh as the build copies it beside the services.
inline void make_credentials(const fs::path& log, const std::vector<std::string>& args) {
  Process p(bin("hexnav-make-credentials"), args, log, {});
  const auto st = p.wait_exit(120s);
  INFO(read_text(log));
  REQUIRE(st.has_value());
  REQUIRE(*st == 0);
}

// One set of credentials for the whole test binary (each make-credentials run costs seconds).
inline const fs::path& credentials() {
  static TempDir dir;
  static const bool made = [] {
    make_credentials(dir / "make.log",
                     {"--out", (dir / "cred").string(), "--quiet", "--roles", "mission-planner executive-1 executive-2 sim-1 observer vehicle-1 ground-station"});
    return true;
  }();
  (void)made;
  static const fs::path cred = dir / "cred";
  return cred;
}

inline dds::Credentials role(const std::string& name) {
  Result<dds::Credentials> c = dds::check_credentials(credentials() / name);
  INFO(error_text(c));
  REQUIRE(c.ok());
  return *c;
}

// A copy of a role directory, owner-only as make-credentials.sh makes them (the services refuse
// a directory open to others before anything else).
inline void copy_role(const fs::path& from, const fs::path& to) {
  fs::copy(from, to);
  fs::permissions(to, fs::perms::owner_all, fs::perm_options::replace);
}

inline std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (auto i = s.find(from); i != std::string::npos; i = s.find(from, i + to.size())) s.replace(i, from.size(), to);
  return s;
}



// A party of the intruder test: `run` in a forked child; finish() (or the destructor) creates
// `stop` and reaps it, returning its exit status (-1: it did not exit normally).
class Party {
 public:
  template <class F>
  Party(const fs::path& stop, F run) : stop_(stop) {
    pid_ = ::fork();
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlives a failed test
      ::_exit(run());
    }
  }
  Party(const Party&) = delete;
  Party& operator=(const Party&) = delete;
  ~Party() { finish(); }
  int finish() {
    if (pid_ > 0) {
      std::ofstream(stop_).put('x');
      int st = 0;
      status_ = ::waitpid(pid_, &st, 0) == pid_ && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      pid_ = 0;
    }
    return status_;
  }

 private:
  fs::path stop_;
  pid_t pid_ = -1;
  int status_ = -1;
};

// `make` must throw DdsError "Not Allowed By Security"; false (and why on stderr) otherwise.
template <class F>
bool refused(const char* what, F make) {
  try {
    make();
  } catch (const dds::DdsError& e) {
    if (std::string(e.what()).find("Not Allowed By Security") != std::string::npos) return true;
    std::fprintf(stderr, "%s: refused, but not by security: %s\n", what, e.what());
    return false;
  }
  std::fprintf(stderr, "%s: allowed\n", what);
  return false;
}

// The observer: may read the executive's status, may not write a path, may not even create the

// Whether a party has been told to stop (its stop file exists).
inline bool stopped(const fs::path& stop) { return fs::exists(stop); }

}  // namespace hexnav::security_test
