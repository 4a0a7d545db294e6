// core::Sha256: the incremental digest and sha256_hex.
#include "catch.h"

#include <string>

#include "core/sha256.h"

namespace wc = washboard::core;

TEST_CASE("sha256: pieces give the digest of the whole", "[core]") {
  CHECK(wc::sha256_hex("abc") ==
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  wc::Sha256 sha;
  sha.update("a");
  sha.update("");
  sha.update("bc");
  CHECK(sha.hex_digest() == wc::sha256_hex("abc"));
}
