// SHA-256 against the test vectors of FIPS 180-2 (appendix B) and of the empty message, whole and streamed.
#include "core/sha256.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/common/test_util.h"

namespace bagflow::core {
namespace {

TEST(Sha256, Fips180OneBlockMessage) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256, EmptyMessage) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

// 56 bytes: the padding no longer fits the block, so it takes a second one.
TEST(Sha256, Fips180TwoBlockMessage) {
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

// A million 'a' fed in pieces that straddle the 64-byte blocks gives FIPS 180-2's digest.
TEST(Sha256, Fips180LongMessageStreamed) {
  Sha256 hash;
  const std::string piece(1000, 'a');
  for (int i = 0; i < 1000; ++i) hash.Update(piece);
  EXPECT_EQ(hash.HexDigest(), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, OfAFileAndOfAMissingOne) {
  const std::string dir = test::FreshTempDir();
  std::ofstream(dir + "/abc.txt", std::ios::binary) << "abc";
  EXPECT_EQ(Sha256OfFile(dir + "/abc.txt"), Sha256Hex("abc"));
  try {
    Sha256OfFile(dir + "/missing.txt");
    FAIL() << "no RuntimeError";
  } catch (const RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.txt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bagflow::core
