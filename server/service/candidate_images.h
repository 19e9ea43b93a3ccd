#pragma once

#include <optional>
#include <string>
#include <vector>

#include "server/session/session_engine.h"
#include "server/space/dance_space.h"

namespace odori::service {

/// How a session's candidates are seen: postures as pictures, routines as animated pictures,
/// routines danced to music as videos with its sound.
enum class CandidateMedia { kPicture, kAnimation, kVideo };

/// What the session's configuration makes of its candidates.
CandidateMedia MediaOf(const session::SessionConfig& config);

/// Where a candidate's picture is: /renders/<session>.<candidate>.png, a routine session's
/// animated WebP, or the MP4 (with its music) of a routine session on music.
std::string ImageUrl(const std::string& session, const std::string& candidate,
                     CandidateMedia media);

/// Adds image URLs to the events that name candidates (generation.started, generation.grown
/// and candidates.assigned), so that clients need not build them.
void AddImageUrls(const std::string& session, CandidateMedia media,
                  std::vector<session::SessionEvent>* events);

/// The postures a session's practice round shows, in order: learned postures other than the
/// base, as they were when the session began (familiar material, so that the practice round
/// teaches the scale without biasing the real items); at most `config.practice`.
std::vector<const space::Posture*> PracticePostures(const space::DanceSpace& space,
                                                    const session::SessionConfig& config);

/// The learned elements an imagined posture came from: `genome` with each imagined element
/// replaced by its first learned ancestor (parent of parent ... until a learned one); nullopt
/// when every element of it is learned, or an element is not in the space.
std::optional<session::Genome> LearnedParents(const space::DanceSpace& space,
                                              const session::Genome& genome);

}  // namespace odori::service
