// The fuzz targets without libFuzzer (the normal and the ASan+UBSan builds): runs a
// target's LLVMFuzzerTestOneInput on every file of the folders named on the command
// line, and on the files named there (its seeds and the regression inputs of its
// findings, tests/fuzz/README.md). Exits 1 when a path is missing or a folder empty;
// a crash or a sanitizer report fails too.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  int inputs = 0;
  for (int a = 1; a < argc; ++a) {
    std::error_code ec;
    std::vector<fs::path> files;
    if (fs::is_regular_file(argv[a], ec)) {
      files.push_back(argv[a]);
    } else {
      for (const fs::directory_entry& entry : fs::directory_iterator(argv[a], ec))
        if (entry.is_regular_file()) files.push_back(entry.path());
    }
    if (ec || files.empty()) {
      std::fprintf(stderr, "replay: %s: %s\n", argv[a], ec ? ec.message().c_str() : "no inputs");
      return 1;
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      std::ifstream in(file, std::ios::binary);
      const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
      ++inputs;
    }
  }
  std::printf("replay: %d inputs, no crash\n", inputs);
  return 0;
}
