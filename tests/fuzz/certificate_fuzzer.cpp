// Fuzz target: the certificate reader (certificates/escape-NNN.json → TubeCertificate).
#include "fuzz_target.hpp"

#include "certnav/certificates/tube_certificate.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <nlohmann/json.hpp>

#include <string>

std::size_t g_accepted_inputs = 0;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json document = certnav::parse_json_text(text, "escape-000.json");
    const certnav::TubeCertificate certificate = certnav::certificate_from_json(document, "escape-000.json");
    (void)certnav::certificate_to_json(certificate);
    ++g_accepted_inputs;
  } catch (const certnav::InputError&) {
  }
  return 0;
}
