// Fuzz target: the scene parser (JSON text → Scene, every field checked).
#include "fuzz_target.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "certnav/lib/scene.hpp"

#include <nlohmann/json.hpp>

#include <string>

std::size_t g_accepted_inputs = 0;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // Through certnav's own parser, with its nesting and size limits (as load_scene reads a file).
    const nlohmann::json document = certnav::parse_json_text(text, "fuzz.json");
    const certnav::Scene scene = certnav::scene_from_json(document, "fuzz.json");
    (void)certnav::scene_to_json(scene);
    ++g_accepted_inputs;
  } catch (const certnav::InputError&) {
  }
  return 0;
}
