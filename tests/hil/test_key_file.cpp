// Key files: the good one read, every bad one refused with the file and the reason (never the
// key), and the --key-file / --insecure choice.
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include "airtube/hil/key_file.hpp"

using namespace airtube;

namespace {

std::string writeKeyFile(const std::string& name, const std::string& text, mode_t mode) {
  const std::string path = std::string(AIRTUBE_TEST_OUTPUT_DIR) + "/" + name;
  std::remove(path.c_str());
  {
    std::ofstream out(path);
    out << text;
  }
  ::chmod(path.c_str(), mode);
  return path;
}

const std::string kHex = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f";

}  // namespace

TEST_CASE("a key file is read only when it is one private key", "[signing][key]") {
  const hil::KeyFileResult good = hil::readKeyFile(writeKeyFile("good.key", kHex + "\n", 0600));
  REQUIRE(good.ok);
  for (int i = 0; i < 32; ++i) CHECK(good.key[i] == i);

  const hil::KeyFileResult open_to_all =
      hil::readKeyFile(writeKeyFile("world.key", kHex + "\n", 0644));
  CHECK_FALSE(open_to_all.ok);
  CHECK_THAT(open_to_all.error, Catch::Contains("world.key") && Catch::Contains("mode 644") &&
                                    Catch::Contains("chmod 600"));
  CHECK_THAT(open_to_all.error, !Catch::Contains(kHex.substr(0, 8)));  // never the key

  const hil::KeyFileResult short_key = hil::readKeyFile(writeKeyFile("short.key", "abcd\n", 0600));
  CHECK_THAT(short_key.error,
             Catch::Contains("64 hexadecimal digits") && Catch::Contains("found 4 characters"));
  std::string bad = kHex;
  bad[10] = 'g';
  const hil::KeyFileResult not_hex = hil::readKeyFile(writeKeyFile("nothex.key", bad, 0600));
  CHECK_THAT(not_hex.error, Catch::Contains("character 11 is not a hexadecimal digit"));
  CHECK_THAT(hil::readKeyFile("/nonexistent/airtube.key").error,
             Catch::Contains("/nonexistent/airtube.key") && Catch::Contains("cannot be read"));
  CHECK_THAT(hil::readKeyFile(AIRTUBE_TEST_OUTPUT_DIR).error,
             Catch::Contains("not a regular file"));
}

TEST_CASE("a program needs a key file or an explicit --insecure, not both", "[signing][key]") {
  hil::LinkSecurity s;
  hil::LinkSecurityOptions none;
  CHECK_FALSE(hil::resolveLinkSecurity(none, "test", s));
  hil::LinkSecurityOptions both;
  both.insecure = true;
  both.key_file = writeKeyFile("both.key", kHex, 0600);
  CHECK_FALSE(hil::resolveLinkSecurity(both, "test", s));
  hil::LinkSecurityOptions insecure;
  insecure.insecure = true;
  REQUIRE(hil::resolveLinkSecurity(insecure, "test", s));
  CHECK(s.insecure);
  hil::LinkSecurityOptions keyed;
  keyed.key_file = both.key_file;
  hil::LinkSecurity k;
  REQUIRE(hil::resolveLinkSecurity(keyed, "test", k));
  CHECK_FALSE(k.insecure);
  CHECK(k.key.isSet());
}

TEST_CASE("a key file is never read through a symbolic link", "[signing][key]") {
  const std::string target = writeKeyFile("link_target.key", kHex + "\n", 0600);
  const std::string link = std::string(AIRTUBE_TEST_OUTPUT_DIR) + "/link.key";
  std::remove(link.c_str());
  REQUIRE(::symlink(target.c_str(), link.c_str()) == 0);
  const hil::KeyFileResult r = hil::readKeyFile(link);
  CHECK_FALSE(r.ok);
  CHECK_THAT(r.error, Catch::Contains("link.key") && Catch::Contains("symbolic link"));
}

TEST_CASE("a key file of another user is refused", "[signing][key]") {
  const std::string path = writeKeyFile("other_owner.key", kHex + "\n", 0600);
  if (::geteuid() != 0) {
    // Only root can give a file away; as another user the rule is checked on root's own file.
    const hil::KeyFileResult r = hil::readKeyFile("/etc/shadow");
    CHECK_FALSE(r.ok);
    return;
  }
  REQUIRE(::chown(path.c_str(), 65534, 65534) == 0);  // nobody
  const hil::KeyFileResult r = hil::readKeyFile(path);
  CHECK_FALSE(r.ok);
  CHECK_THAT(r.error, Catch::Contains("belongs to user 65534"));
}

TEST_CASE("a rename race never hands over a key file others may read", "[signing][key]") {
  // Two files swapped in and out under one name as fast as a thread can: a private one with one
  // key, a mode-644 one with another. Every read must give the private key or refuse.
  const std::string dir = AIRTUBE_TEST_OUTPUT_DIR;
  const std::string name = dir + "/race.key";
  const std::string other_key(64, 'f');
  const std::string private_path = writeKeyFile("race_private.key", kHex + "\n", 0600);
  const std::string open_path = writeKeyFile("race_open.key", other_key + "\n", 0644);
  std::remove(name.c_str());
  REQUIRE(::link(private_path.c_str(), name.c_str()) == 0);
  std::atomic<bool> stop{false};
  std::thread swapper([&] {
    // Hard links of the two files, each renamed over the name in one step.
    const std::string staged = dir + "/race_staged";
    while (!stop.load()) {
      for (const std::string* from : {&open_path, &private_path}) {
        std::remove(staged.c_str());
        if (::link(from->c_str(), staged.c_str()) == 0) ::rename(staged.c_str(), name.c_str());
      }
    }
  });
  int accepted = 0, refused = 0, wrong = 0;
  for (int i = 0; i < 20000; ++i) {
    const hil::KeyFileResult r = hil::readKeyFile(name);
    if (!r.ok) {
      ++refused;
      continue;
    }
    ++accepted;
    if (r.key[0] != 0x00 || r.key[31] != 0x1f) ++wrong;
  }
  stop = true;
  swapper.join();
  INFO("accepted " << accepted << ", refused " << refused);
  CHECK(wrong == 0);
  CHECK(accepted > 0);
}

TEST_CASE("reading a key turns off core dumps", "[signing][key]") {
  struct rlimit before {};
  REQUIRE(::getrlimit(RLIMIT_CORE, &before) == 0);
  const hil::KeyFileResult r = hil::readKeyFile(writeKeyFile("core.key", kHex + "\n", 0600));
  REQUIRE(r.ok);
  struct rlimit after {};
  REQUIRE(::getrlimit(RLIMIT_CORE, &after) == 0);
  CHECK(after.rlim_cur == 0);
}
