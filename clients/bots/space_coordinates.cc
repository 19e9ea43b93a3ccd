#include "clients/bots/space_coordinates.h"

namespace odori::bots {

std::shared_ptr<const ElementCoordinates> CoordinatesOf(const space::DanceSpace& s) {
  auto out = std::make_shared<ElementCoordinates>();
  for (std::size_t l = 0; l < s.limbs().size(); ++l) {
    const space::ElementTable& t = s.elements(static_cast<int>(l));
    std::vector<std::int64_t>& ids = out->limbs.emplace_back();
    for (std::size_t r = 0; r < t.size(); ++r) {
      ids.push_back(t.id(r));
      out->at[t.id(r)] = s.ScaledValues(static_cast<int>(l), r);
      if (t.origin(r) == space::Origin::kLearned) out->learned.insert(t.id(r));
    }
  }
  return out;
}

}  // namespace odori::bots
