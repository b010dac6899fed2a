// Key files: the good one read, every bad one refused with the file and the reason (never the
// key), and the --key-file / --insecure choice.
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <string>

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
