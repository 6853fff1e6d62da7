// Replays every file given (or every file in the folders given) through the fuzz target: the seed
// corpus and every past finding run in ctest with the normal build. Fails on any uncaught exception.
#include "fuzz_target.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  std::size_t replayed = 0, expect_accepted = 0;
  for (int k = 1; k < argc; ++k) {
    if (std::string(argv[k]) == "--expect-accepted" && k + 1 < argc) {
      expect_accepted = std::stoul(argv[++k]);
      continue;
    }
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(argv[k])) {
      for (const auto& entry : std::filesystem::directory_iterator(argv[k])) files.push_back(entry.path());
    } else {
      files.emplace_back(argv[k]);
    }
    for (const auto& file : files) {
      std::ifstream in(file, std::ios::binary);
      const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
      try {
        LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      } catch (const std::exception& e) {
        std::cerr << file << ": uncaught " << e.what() << '\n';
        return 1;
      }
      ++replayed;
    }
  }
  std::cout << "replayed " << replayed << " inputs, " << g_accepted_inputs << " accepted\n";
  return replayed > 0 && g_accepted_inputs >= expect_accepted ? 0 : 1;
}
