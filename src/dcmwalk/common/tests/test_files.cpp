// Tests of the file helpers: SHA-256 against digests computed by coreutils' sha256sum and Python's hashlib (other
// implementations), atomic writes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "dcmwalk/common/files.hpp"

using namespace dcmwalk;

TEST(Sha256, MatchesDigestsOfOtherImplementations) {
  // printf '...' | sha256sum
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  // 56 bytes: the padding needs a second block
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  // hashlib.sha256(bytes(range(256)) * 5): 1280 bytes, every byte value, 21 blocks
  std::string all;
  for (int r = 0; r < 5; ++r)
    for (int b = 0; b < 256; ++b) all += static_cast<char>(b);
  EXPECT_EQ(sha256Hex(all), "d414b085826eb06778483ba35564dc849e643359f69ed9747878ba6e54985bed");
}

TEST(WriteFileAtomic, ReplacesTheFileWholeAndLeavesNoTemporaryOrThrowsWithThePath) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("dcmwalk_files_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "summary.json").string();
  writeFileAtomic(path, "{\"a\": 1}\n");
  writeFileAtomic(path, "{\"b\": 2}\n");
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "{\"b\": 2}\n");
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file();
  EXPECT_EQ(n, 1);  // no temporary file left
  for (const std::string bad : {(dir / "no" / "such" / "x.json").string(), dir.string()}) {
    try {
      writeFileAtomic(bad, "x");
      ADD_FAILURE() << "no error for " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}
