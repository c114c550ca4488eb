#pragma once
// An ssh server on one host of the netns rig (netns_rig.hpp), for the launcher's ssh
// runner: Dropbear (dropbear-bin) in the host's namespace on <its address>:2222, started in
// a mount namespace of its own where /etc/passwd is a copy with root's home in the test's
// directory and the login records are /dev/null. The one key it accepts is a fresh
// ed25519 pair of the test (ssh-keygen); no file of the machine's ssh setup or login
// records is changed. The client side is an
// ssh_config that names the host "host-<name>" (OpenSSH's ssh -F). Root only, as the rig.

#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "netns_rig.hpp"
#include "process_group.hpp"

namespace twr::test {

class SshHost {
 public:
  static constexpr const char* kPort = "2222";
  /// The login records the server writes (wtmp, lastlog, btmp, utmp) go to /dev/null in
  /// its mount namespace: the machine's own records get none of the test's logins.
  static constexpr const char* kNoLoginRecords =
      "for f in /var/log/wtmp /var/log/lastlog /var/log/btmp /run/utmp /var/run/utmp; do "
      "if [ -f \"$f\" ]; then mount -n --bind /dev/null \"$f\" || exit 1; fi; done; ";

  /// Starts the server on host `index` (0-2: a, b, c) of `hosts` as `g`'s child "sshd";
  /// its files go to `dir`. ok() is false, with error() saying why, when a program is
  /// missing or the server does not listen within 10 s.
  SshHost(ProcessGroup& g, const Hosts& hosts, int index, const std::filesystem::path& dir)
      : name_(std::string("host-") + Hosts::kNames[index]), config_(dir / "ssh_config") {
    namespace fs = std::filesystem;
    for (const char* p : {"/usr/sbin/dropbear", "/usr/bin/dropbearkey", "/usr/bin/ssh",
                          "/usr/bin/ssh-keygen", "/usr/bin/unshare"}) {
      if (!fs::exists(p)) {
        error_ = std::string(p) +
                 " is missing (scripts/install-deps installs dropbear-bin and openssh-client)";
        return;
      }
    }
    const fs::path home = dir / "home", key = dir / "id", host_key = dir / "host_key",
                   passwd = dir / "passwd";
    fs::create_directories(home / ".ssh");
    fs::remove(key);
    fs::remove(dir / "id.pub");
    fs::remove(host_key);
    fs::remove(dir / "dropbear.pid");
    if (!run("/usr/bin/ssh-keygen -q -t ed25519 -N '' -f " + key.string()) ||
        !run("/usr/bin/dropbearkey -t ed25519 -f " + host_key.string())) {
      return;
    }
    fs::copy_file(dir / "id.pub", home / ".ssh" / "authorized_keys",
                  fs::copy_options::overwrite_existing);
    chmod(home.c_str(), 0755);
    chmod((home / ".ssh").c_str(), 0700);
    chmod((home / ".ssh" / "authorized_keys").c_str(), 0600);
    // /etc/passwd with root's home in `dir`: the server reads its authorized_keys there.
    std::istringstream lines(read_file("/etc/passwd"));
    std::ofstream out(passwd);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("root:", 0) == 0) {
        std::vector<std::string> f;
        std::istringstream fields(line);
        for (std::string x; std::getline(fields, x, ':');) f.push_back(x);
        if (f.size() == 7) f[5] = home.string();
        line.clear();
        for (std::size_t i = 0; i < f.size(); ++i) line += (i ? ":" : "") + f[i];
      }
      out << line << "\n";
    }
    out.close();
    const std::string address = Hosts::address(index);
    g.start(
        "sshd",
        hosts.on(Hosts::kNames[index],
                 {"/usr/bin/unshare", "--mount", "--propagation", "private", "/bin/sh", "-c",
                  "mount -n --bind " + passwd.string() + " /etc/passwd && " + kNoLoginRecords +
                      "exec /usr/sbin/dropbear -F -E -s -e -m -r " + host_key.string() + " -p " +
                      address + ":" + kPort + " -P " + (dir / "dropbear.pid").string()}));
    std::ofstream(config_)
        << "Host " << name_ << "\n  HostName " << address << "\n  Port " << kPort
        << "\n  User root\n  IdentityFile " << key.string()
        << "\n  IdentitiesOnly yes\n  StrictHostKeyChecking no\n  UserKnownHostsFile /dev/null"
           "\n  LogLevel ERROR\n  BatchMode yes\n";
    // Listening: the server writes its pid file after its socket listens.
    if (!wait_for_file(dir / "dropbear.pid", std::chrono::seconds(10))) {
      error_ =
          "dropbear did not listen on " + address + ":" + kPort + " within 10 s: " + g.log("sshd");
      return;
    }
    ok_ = true;
  }

  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }
  /// The client's config file (ssh -F) and the host's name in it.
  std::string config() const { return config_.string(); }
  const std::string& name() const { return name_; }

 private:
  bool run(const std::string& command) {
    const std::string out = capture(command + " 2>&1; echo \"rc=$?\"");
    if (out.find("rc=0") != std::string::npos) return true;
    error_ = "'" + command + "': " + out;
    return false;
  }

  std::string name_;
  std::filesystem::path config_;
  bool ok_ = false;
  std::string error_;
};

}  // namespace twr::test
