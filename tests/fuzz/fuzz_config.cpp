// libFuzzer target for the config loader: the input as a YAML config (Config::from_yaml_text), and each
// of its lines holding '=' as a --set override (Config::set). Bad input must raise ConfigError only;
// any other exception, a crash, a leak or undefined behaviour is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stridemap/config/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const stridemap::Config c = stridemap::Config::from_yaml_text(text, "<fuzz>");
    // Reading back what was accepted must not throw anything but ConfigError either.
    for (const std::string& key : c.keys()) (void)c.value(key);
  } catch (const stridemap::ConfigError&) {
  }
  stridemap::Config overrides;
  size_t begin = 0;
  while (begin <= text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(begin, end - begin);
    if (line.find('=') != std::string::npos) {
      try {
        overrides.set(line);
      } catch (const stridemap::ConfigError&) {
      }
    }
    begin = end + 1;
  }
  return 0;
}
