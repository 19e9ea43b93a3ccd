#pragma once

#include <string>

#include "common/result.h"
#include "server/service/client_link.h"
#include "server/service/invitations.h"
#include "server/service/loaded_spaces.h"
#include "server/service/session_host.h"

namespace odori::service {

// What the dashboard and the scoring page are sent, as the JSON objects of protocol results
// (docs/PROTOCOL.md): the views of the server's state, in one place.

/// session.get (and session.create, session.control): a session as `who` may see it. An
/// evaluator sees its own candidates in its own order and which it has scored; an operator
/// sees every candidate with its genome, the panel with each evaluator's progress and checks,
/// the best so far, the panel's agreement and what the machine evaluator did.
std::string SessionJson(const LiveSession& session, const Principal& who,
                        const Invitations& invitations);

/// session.list: every session served, with its phase and progress.
std::string SessionListJson(const SessionHost& host);

/// space.list: every space of the database with its limbs, learned postures and routines;
/// Error when one cannot be read.
Result<std::string> SpaceListJson(LoadedSpaces& spaces);

}  // namespace odori::service
