// Replays every committed corpus file and crash reproducer of one fuzz target through the same
// entry point libFuzzer calls (LLVMFuzzerTestOneInput, linked in from the target's source), in
// the normal GCC build, without libFuzzer. A finding aborts the test binary with the invariant
// that failed (see fuzz_util.h); an escaping exception fails the test naming the file.
//
// Built once per target with TRIGRASP_FUZZ_TARGET set to the target's name; reads
// tests/fuzz/corpus/<target>/ and tests/fuzz/crashes/<target>/.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> Inputs(const std::string& kind) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(TRIGRASP_SOURCE_DIR) / "tests/fuzz" / kind / TRIGRASP_FUZZ_TARGET;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

int Replay(const std::vector<fs::path>& files) {
  int replayed = 0;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    std::ifstream in(file, std::ios::binary);
    if (!in) {
      ADD_FAILURE() << "cannot read " << file;
      continue;
    }
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NO_THROW(
        LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()))
        << file;
    ++replayed;
  }
  return replayed;
}

TEST(FuzzCorpusReplay, EveryCorpusFileAndReproducerRunsCleanly) {
  const auto corpus = Inputs("corpus");
  // The seed corpus is committed with the target; an empty folder means a broken checkout.
  ASSERT_FALSE(corpus.empty()) << "no corpus for " << TRIGRASP_FUZZ_TARGET;
  // Reproducers of past findings (none for a target that never found anything).
  const auto crashes = Inputs("crashes");
  EXPECT_EQ(Replay(corpus), static_cast<int>(corpus.size()));
  EXPECT_EQ(Replay(crashes), static_cast<int>(crashes.size()));
}

}  // namespace
