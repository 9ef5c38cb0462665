// A main for the fuzz targets without libFuzzer (the regular gcc build): feeds
// every file named on the command line, or found under a named folder, to
// LLVMFuzzerTestOneInput once. ctest runs it over the seed corpora and the
// found crashes (tests/fuzz/regressions/), so every crash libFuzzer ever found
// stays a test. `--max_files N` caps the files taken from each folder.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  size_t max_files = SIZE_MAX;
  std::vector<std::filesystem::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--max_files" && i + 1 < argc) {
      max_files = std::strtoull(argv[++i], nullptr, 10);
      continue;
    }
    std::error_code ec;
    if (!std::filesystem::is_directory(arg, ec)) {
      inputs.emplace_back(arg);
      continue;
    }
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(arg, ec)) {
      if (entry.is_regular_file()) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());  // the same files every run
    if (files.size() > max_files) files.resize(max_files);
    inputs.insert(inputs.end(), files.begin(), files.end());
  }
  for (const std::filesystem::path& path : inputs) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "cannot read %s\n", path.c_str());
      return 2;
    }
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("replayed %zu inputs\n", inputs.size());
  return 0;
}
