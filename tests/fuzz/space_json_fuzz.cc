// Any bytes as a space JSON export (`odori space import`): the reader never crashes, and a space
// it accepts has every element inside its limb's joint domains.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "server/space/space_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 16)) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto space = odori::space::ReadSpaceJson(text, "fuzz.json");
  if (!space.ok()) {
    if (space.error().message.empty()) std::abort();
    return 0;
  }
  const odori::space::DanceSpace& s = *space;
  for (std::size_t l = 0; l < s.limbs().size(); ++l) {
    const odori::space::ElementTable& table = s.elements(static_cast<int>(l));
    const std::vector<int>& joints = s.limbs()[l].joints;
    for (std::size_t row = 0; row < table.size(); ++row) {
      const auto values = table.values(row);
      if (values.size() != joints.size()) std::abort();
      for (std::size_t k = 0; k < joints.size(); ++k)
        if (!s.joints()[static_cast<std::size_t>(joints[k])].Contains(values[k], 1e-6)) std::abort();
    }
  }
  return 0;
}
