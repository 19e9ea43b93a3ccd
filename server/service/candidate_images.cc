#include "server/service/candidate_images.h"

#include <nlohmann/json.hpp>

namespace odori::service {

using nlohmann::json;

CandidateMedia MediaOf(const session::SessionConfig& config) {
  if (!config.routines.enabled) return CandidateMedia::kPicture;
  return config.routines.music.empty() ? CandidateMedia::kAnimation : CandidateMedia::kVideo;
}

std::string ImageUrl(const std::string& session, const std::string& candidate,
                     CandidateMedia media) {
  // Routine sessions have no practice round, so every item of theirs is a routine.
  const char* ext = media == CandidateMedia::kVideo       ? ".mp4"
                    : media == CandidateMedia::kAnimation ? ".webp"
                                                          : ".png";
  return "/renders/" + session + "." + candidate + ext;
}

void AddImageUrls(const std::string& session, CandidateMedia media,
                  std::vector<session::SessionEvent>* events) {
  for (session::SessionEvent& e : *events) {
    if (e.name == "generation.started" || e.name == "generation.grown") {
      json data = json::parse(e.data_json);
      for (json& c : data["candidates"]) c["image"] = ImageUrl(session, c["candidate"], media);
      e.data_json = data.dump();
    } else if (e.name == "candidates.assigned") {
      json data = json::parse(e.data_json);
      json images = json::array();
      for (const json& c : data["order"]) images.push_back(ImageUrl(session, c, media));
      data["images"] = images;
      e.data_json = data.dump();
    }
  }
}

std::vector<const space::Posture*> PracticePostures(const space::DanceSpace& space,
                                                    const session::SessionConfig& config) {
  std::vector<const space::Posture*> items;
  for (const space::Posture& p : space.postures()) {
    if (static_cast<int>(items.size()) >= config.practice) break;
    if (p.demonstration != 0 && p.id != config.base && (!config.below_id || p.id < config.below_id))
      items.push_back(&p);
  }
  return items;
}

std::optional<session::Genome> LearnedParents(const space::DanceSpace& space,
                                              const session::Genome& genome) {
  session::Genome parents = genome;
  bool imagined = false;
  for (space::ElementId& id : parents) {
    // Parents have smaller ids than their children, so the walk ends.
    for (int step = 0; step < 1 << 20; ++step) {
      const std::optional<space::ElementRef> at = space.FindElement(id);
      if (!at) return std::nullopt;
      const space::ElementTable& table = space.elements(at->limb);
      if (table.origin(at->row) == space::Origin::kLearned) break;
      imagined = true;
      id = table.source(at->row);
    }
  }
  if (!imagined) return std::nullopt;
  return parents;
}

}  // namespace odori::service
