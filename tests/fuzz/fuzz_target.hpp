#pragma once
// The fuzz targets share one entry point, LLVMFuzzerTestOneInput. Built with clang's
// -fsanitize=fuzzer it is a libFuzzer binary (tests/fuzz/CMakeLists.txt, scripts/fuzz.sh); built
// with the normal tool chain, replay_main.cpp feeds it every file of its corpus, so the seeds and
// every finding are regression tests in ctest.
//
// Contract: any input either parses or raises certnav::InputError (a user-facing error naming the
// file and field); any other exception, a crash, a sanitizer report or a hang is a finding.

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

/// Inputs the target parsed without an error (the replay checks the seeds really are accepted).
extern std::size_t g_accepted_inputs;
