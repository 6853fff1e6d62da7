// Fuzz target: the scene parser (JSON text → Scene, every field checked).
#include "fuzz_target.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/scene.hpp"

#include <nlohmann/json.hpp>

#include <string>

std::size_t g_accepted_inputs = 0;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const nlohmann::json document = nlohmann::json::parse(text, nullptr, false);
  if (document.is_discarded()) return 0;  // not JSON: parse_json_file turns this into an InputError
  try {
    const certnav::Scene scene = certnav::scene_from_json(document, "fuzz.json");
    (void)certnav::scene_to_json(scene);
    ++g_accepted_inputs;
  } catch (const certnav::InputError&) {
  }
  return 0;
}
